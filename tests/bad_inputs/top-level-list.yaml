# Bad input: top level list; expected error: 'expected a mapping'
- a
- b
