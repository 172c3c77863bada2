# Tutorial 8: the lab's own words, merged over the shipped lexicon (docs/language.md).
# The lexicon gives each word its grammatical role (and, for verbs, a meaning class the
# parser needs); what the words ground to is learned from the cases in lab_cases.jsonl.
format_version: 1
types:
  bucket:                       # a new object type, named "bucket" or "pail"
    words: [bucket, pail]
    size: [0.35, 0.35, 0.4]
    shape: cylinder
verbs:
  approach: [dock]              # "dock at X": in this lab, drive up to X and face it
