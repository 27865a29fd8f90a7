# Bad input: comments only; expected error: 'the file is empty'
# nothing here
