# The drake_dcg lexicon (SPEC section 3). One place for every word: scene
# validation, the grammar, the features, saved models and the corpus generator
# all read it. Users extend it with a file of the same shape (see
# drake_dcg.lexicon.load_lexicon); entries there add to or override these.
format_version: 1

# Object types: the nouns that name them, the default size (x, y, z in m) used
# when a scene gives none, and the collision/visual shape of the generated SDF
# (box | cylinder | sphere).
types:
  box:    {words: [box, crate, package, cube, block, carton], size: [0.4, 0.4, 0.4], shape: box}
  table:  {words: [table, desk, counter, bench],              size: [0.7, 1.2, 0.75], shape: table}
  chair:  {words: [chair, seat, stool],                       size: [0.5, 0.5, 0.9], shape: box}
  couch:  {words: [couch, sofa],                              size: [0.9, 2.0, 0.8], shape: box}
  sink:   {words: [sink, basin],                              size: [0.5, 0.6, 0.9], shape: box}
  fridge: {words: [fridge, refrigerator],                     size: [0.7, 0.7, 1.8], shape: box}
  hammer: {words: [hammer, mallet],                           size: [0.35, 0.1, 0.05], shape: box}
  pipe:   {words: [pipe, tube],                               size: [1.0, 0.1, 0.1], shape: box}
  bottle: {words: [bottle, jug],                              size: [0.1, 0.1, 0.3], shape: cylinder}
  cone:   {words: [cone, pylon],                              size: [0.3, 0.3, 0.5], shape: cylinder}
  barrel: {words: [barrel, drum],                             size: [0.6, 0.6, 0.9], shape: cylinder}
  ball:   {words: [ball, sphere],                             size: [0.3, 0.3, 0.3], shape: sphere}

# Nouns that stand for any type.
any_type: [object, item, thing]

# Colours, with the RGBA used to draw them.
colors:
  red:    [0.85, 0.10, 0.10, 1.0]
  green:  [0.10, 0.65, 0.20, 1.0]
  blue:   [0.10, 0.30, 0.85, 1.0]
  yellow: [0.95, 0.85, 0.10, 1.0]
  orange: [0.95, 0.50, 0.05, 1.0]
  purple: [0.55, 0.20, 0.70, 1.0]
  white:  [0.95, 0.95, 0.95, 1.0]
  black:  [0.10, 0.10, 0.10, 1.0]
