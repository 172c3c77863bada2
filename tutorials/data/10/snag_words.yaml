# Tutorial 10: the workshop's own manipulation verb, merged over the shipped lexicon (docs/language.md).
# The lexicon gives "snag" its grammatical role: a verb with an object, like "touch" (the parser
# needs a class); what it grounds to - holding(gripper, X), a pick-up - is learned from the cases
# in snag_cases.jsonl, never written here.
format_version: 1
verbs:
  touch: [snag]                 # "snag the cup": in this workshop, pick it up
