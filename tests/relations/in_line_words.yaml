# The words of the in_line relation (tests/relations/in_line.py): a preposition of its own, so the
# grounding model sees the word itself ("pw=in line with") and can learn that it means in_line.
format_version: 1
prepositions:
  in line with:    {tags: [IN, NN, IN], relation: near, own_word: true}
