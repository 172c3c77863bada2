# The drake_dcg lexicon (SPEC section 3). One place for every word: scene
# validation, the grammar, the features, saved models and the corpus generator
# all read it. Users extend it with a file of the same shape (see
# drake_dcg.lexicon.load_lexicon); entries there add to or override these.
format_version: 1
# Release of the shipped word lists. A model saves the lexicon it was trained
# with; one saved from an older release is upgraded on load with this file's
# newer words and rules (drake_dcg.lexicon.from_mapping).
lexicon_version: 3   # 3: round-2 wording (SPEC 8.1, 8.4): new sections and scope rules

# Object types: the nouns that name them, the default size (x, y, z in m) used
# when a scene gives none, and the collision/visual shape of the generated SDF
# (box | cylinder | sphere).
# fronted: true (SPEC 9.1): "in front of / behind X" and, from behind X, its left / right are X's own.
types:
  box:    {words: [box, crate, package, cube, block, carton], size: [0.4, 0.4, 0.4], shape: box}
  table:  {words: [table, desk, counter, bench],              size: [0.7, 1.2, 0.75], shape: table}
  chair:  {words: [chair, seat, stool],                       size: [0.5, 0.5, 0.9], shape: box, fronted: true}
  couch:  {words: [couch, sofa, settee],                      size: [0.9, 2.0, 0.8], shape: box, fronted: true}   # settee: British (blind14)
  sink:   {words: [sink, basin],                              size: [0.5, 0.6, 0.9], shape: box, fronted: true}
  fridge: {words: [fridge, refrigerator],                     size: [0.7, 0.7, 1.8], shape: box, fronted: true}
  hammer: {words: [hammer, mallet],                           size: [0.35, 0.1, 0.05], shape: box}
  pipe:   {words: [pipe, tube],                               size: [1.0, 0.1, 0.1], shape: box}
  bottle: {words: [bottle, jug],                              size: [0.1, 0.1, 0.3], shape: cylinder}
  cone:   {words: [cone, pylon],                              size: [0.3, 0.3, 0.5], shape: cylinder}
  barrel: {words: [barrel, drum],                             size: [0.6, 0.6, 0.9], shape: cylinder}
  ball:   {words: [ball, sphere],                             size: [0.3, 0.3, 0.3], shape: sphere}
  # Schema 3 (SPEC 9.8): small things to pick up, and a shelf (a surface at its height).
  # "block" and "cube" still name boxes here (section 3's meaning); SPEC 9.8's rule that
  # they name blocks in a scene with blocks belongs to the manipulation language.
  block:  {words: [brick],                                    size: [0.05, 0.05, 0.05], shape: box}
  cup:    {words: [cup, mug, glass],                          size: [0.08, 0.08, 0.10], shape: cylinder}
  can:    {words: [can, tin],                                 size: [0.066, 0.066, 0.12], shape: cylinder}
  shelf:  {words: [shelf, rack],                              size: [0.4, 1.0, 0.7], shape: box}

# Nouns that stand for any type.
any_type: [object, item, thing, thingy, thingie]   # "thingy": a child's word for a thing (blind7)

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

# ---------------------------------------------------------------------------
# The language front end (drake_dcg.language) reads the sections below. The
# grammar's lexical rules are generated from them at load time, so a word added
# here (or in a user file) is parsed with no change to the grammar file.
# Tags are Penn Treebank tags.

# Determiners before a noun (the, your, its ...), with their tag.
determiners:
  the: DT
  a: DT
  an: DT
  this: DT
  that: DT
  your: PRP$
  its: PRP$
  any: DT      # schema 2: "go to any box" (an indefinite, see indefinite_determiners)

# Size and place adjectives (SPEC section 3): the property compared (area of
# the footprint, height, or distance from the robot base origin to the
# object's footprint), which end wins (max or min) and the degree (positive
# JJ, comparative JJR, superlative JJS).
size_adjectives:
  big:      {property: area, direction: max, degree: positive}
  large:    {property: area, direction: max, degree: positive}
  small:    {property: area, direction: min, degree: positive}
  little:   {property: area, direction: min, degree: positive}
  wee:      {property: area, direction: min, degree: positive}   # Scottish / Northern English "little" (blind14)
  tall:     {property: height, direction: max, degree: positive}
  short:    {property: height, direction: min, degree: positive}
  bigger:   {property: area, direction: max, degree: comparative}
  larger:   {property: area, direction: max, degree: comparative}
  smaller:  {property: area, direction: min, degree: comparative}
  taller:   {property: height, direction: max, degree: comparative}
  shorter:  {property: height, direction: min, degree: comparative}
  nearer:   {property: distance, direction: min, degree: comparative}
  closer:   {property: distance, direction: min, degree: comparative}
  farther:  {property: distance, direction: max, degree: comparative}
  further:  {property: distance, direction: max, degree: comparative}
  biggest:  {property: area, direction: max, degree: superlative}
  largest:  {property: area, direction: max, degree: superlative}
  smallest: {property: area, direction: min, degree: superlative}
  tallest:  {property: height, direction: max, degree: superlative}
  shortest: {property: height, direction: min, degree: superlative}
  nearest:  {property: distance, direction: min, degree: superlative}
  closest:  {property: distance, direction: min, degree: superlative}
  farthest: {property: distance, direction: max, degree: superlative}
  furthest: {property: distance, direction: max, degree: superlative}

# Robot parts: the frame they name (gripper | base) and their tag.
robot_parts:
  gripper:  {frame: gripper, tag: NN}
  hand:     {frame: gripper, tag: NN}
  arm:      {frame: gripper, tag: NN}
  claw:     {frame: gripper, tag: NN}   # what children and texters call the gripper (blind7, blind9)
  grabber:  {frame: gripper, tag: NN}
  pincer:   {frame: gripper, tag: NN}
  pincers:  {frame: gripper, tag: NN}
  base:     {frame: base, tag: NN}
  robot:    {frame: base, tag: NN}
  yourself: {frame: base, tag: PRP}

# Verbs by meaning (SPEC sections 3 and 5), base forms (tag VB).
verbs:
  go: [go, move, walk, drive, run, navigate, travel, proceed, head, get, come, roll, ride, steer, return,
       stand, park, wait, stop,   # SPEC 8.4: stand / park / stop / wait with a place mean go
       scoot, shuffle, dock]      # SPEC 9.5: known motion verbs widen
  approach: [approach, visit, reach, find, join]
  leave: [leave, exit, depart, vacate, flee]
  touch: [touch, tap, hit, bump, poke, contact]
  face: [face]
  stay_away: [avoid]
  put: [put, place, bring, hold, raise]

# Multi-word verbs: the first word is the verb (a VB token), the rest is the
# start of its PP ("look at the box" = (VP (VB look) (PP (IN at) (NP ...)))).
# The rest must be (the start of) a preposition listed below.
phrasal_verbs:
  turn to: face
  turn toward: face
  turn towards: face
  look at: face
  look toward: face
  look towards: face
  point at: face
  point to: face
  point toward: face
  point towards: face
  keep away from: stay_away
  stay away from: stay_away
  keep clear of: stay_away
  stay clear of: stay_away
  steer clear of: stay_away   # "steer clear of the chair on the way" (a go verb + 'clear of' read it at the end)
  keep far from: stay_away
  stay far from: stay_away
  turn away from: face          # SPEC 8.4 facing away: the PP "away from X" inverts the facing
  look away from: face

# -ing forms (tag VBG), used after "while" and "without". A verb missing here
# (e.g. one a user adds) gets a regular -ing form computed from spelling.
ing_forms:
  go: going
  move: moving
  walk: walking
  drive: driving
  run: running
  navigate: navigating
  travel: traveling
  proceed: proceeding
  head: heading
  get: getting
  come: coming
  roll: rolling
  ride: riding
  steer: steering
  return: returning
  approach: approaching
  visit: visiting
  reach: reaching
  find: finding
  join: joining
  leave: leaving
  exit: exiting
  depart: departing
  vacate: vacating
  flee: fleeing
  touch: touching
  tap: tapping
  hit: hitting
  bump: bumping
  poke: poking
  contact: contacting
  face: facing
  avoid: avoiding
  put: putting
  place: placing
  bring: bringing
  hold: holding
  raise: raising
  turn: turning
  look: looking
  point: pointing
  keep: keeping
  stay: staying
  stand: standing
  park: parking
  wait: waiting
  stop: stopping
  scoot: scooting
  shuffle: shuffling
  dock: docking

# Prepositions that head a spatial PP: their words with one tag each, and the
# relation they name on their own (near | left | right | front | back | away).
# Multi-word prepositions are several tokens of one flat PP (docs/language.md).
prepositions:
  to:              {tags: [TO], relation: near}
  toward:          {tags: [IN], relation: near}
  towards:         {tags: [IN], relation: near}
  at:              {tags: [IN], relation: near}
  near:            {tags: [IN], relation: near}
  by:              {tags: [IN], relation: near}
  beside:          {tags: [IN], relation: near}
  near to:         {tags: [IN, TO], relation: near}
  next to:         {tags: [JJ, TO], relation: near}
  close to:        {tags: [RB, TO], relation: near}
  over to:         {tags: [RB, TO], relation: near}   # SPEC 8.4: "drive over to X", "go up to X"
  # own_word: the model also sees the word itself, since its meaning differs from the relation's
  # other prepositions ("put your hand on X" touches, "put your hand near X" does not)
  for:             {tags: [IN], relation: near, own_word: true}  # SPEC 8.4: "reach for X" (the gripper)
  "on":            {tags: [IN], relation: near, own_word: true}  # SPEC 8.4: "put your hand on X" = touch X
  your back to:    {tags: [PRP$, NN, TO], relation: away}  # SPEC 8.4: "turn your back to X" = face away
  up to:           {tags: [RB, TO], relation: near}
  over by:         {tags: [RB, IN], relation: near}   # "go over by the fridge": like "over to"
  over near:       {tags: [RB, IN], relation: near}
  over next to:    {tags: [RB, JJ, TO], relation: near}
  the left side of:     {tags: [DT, NN, NN, IN], relation: left}    # SPEC 8.4: "side of"
  the right side of:    {tags: [DT, NN, NN, IN], relation: right}
  the front side of:    {tags: [DT, NN, NN, IN], relation: front}
  the back side of:     {tags: [DT, NN, NN, IN], relation: back}
  to the left side of:  {tags: [TO, DT, NN, NN, IN], relation: left}
  to the right side of: {tags: [TO, DT, NN, NN, IN], relation: right}
  to the front side of: {tags: [TO, DT, NN, NN, IN], relation: front}
  to the back side of:  {tags: [TO, DT, NN, NN, IN], relation: back}
  # "get on the left side of X": the place as people say it (docs/language.md, Round 2 wording)
  on the left side of:  {tags: [IN, DT, NN, NN, IN], relation: left}
  on the right side of: {tags: [IN, DT, NN, NN, IN], relation: right}
  on the front side of: {tags: [IN, DT, NN, NN, IN], relation: front}
  on the back side of:  {tags: [IN, DT, NN, NN, IN], relation: back}
  on the left of:       {tags: [IN, DT, NN, IN], relation: left}
  on the right of:      {tags: [IN, DT, NN, IN], relation: right}
  behind:          {tags: [IN], relation: back}
  in front of:     {tags: [IN, NN, IN], relation: front}
  in back of:      {tags: [IN, NN, IN], relation: back}
  to the left of:  {tags: [TO, DT, NN, IN], relation: left}
  to the right of: {tags: [TO, DT, NN, IN], relation: right}
  to the front of: {tags: [TO, DT, NN, IN], relation: front}
  to the back of:  {tags: [TO, DT, NN, IN], relation: back}
  the left of:     {tags: [DT, NN, IN], relation: left}
  the right of:    {tags: [DT, NN, IN], relation: right}
  the front of:    {tags: [DT, NN, IN], relation: front}
  the back of:     {tags: [DT, NN, IN], relation: back}
  toward the front of:  {tags: [IN, DT, NN, IN], relation: front}   # "head toward the back of the couch"
  toward the back of:   {tags: [IN, DT, NN, IN], relation: back}
  toward the left of:   {tags: [IN, DT, NN, IN], relation: left}
  toward the right of:  {tags: [IN, DT, NN, IN], relation: right}
  towards the front of: {tags: [IN, DT, NN, IN], relation: front}
  towards the back of:  {tags: [IN, DT, NN, IN], relation: back}
  towards the left of:  {tags: [IN, DT, NN, IN], relation: left}
  towards the right of: {tags: [IN, DT, NN, IN], relation: right}
  at the front of:      {tags: [IN, DT, NN, IN], relation: front}   # "go at the back of the couch"
  at the back of:       {tags: [IN, DT, NN, IN], relation: back}
  at the left of:       {tags: [IN, DT, NN, IN], relation: left}
  at the right of:      {tags: [IN, DT, NN, IN], relation: right}
  away from:       {tags: [RB, IN], relation: away}
  far from:        {tags: [RB, IN], relation: away}
  far away from:   {tags: [RB, RB, IN], relation: away}
  clear of:        {tags: [JJ, IN], relation: away}
  adjacent to:     {tags: [JJ, TO], relation: near}   # formal "next to" (blind13)
  alongside:       {tags: [IN], relation: near}

# The other function words, by the role they play in the grammar.
instrument_prepositions: {with: IN}     # "with your gripper"
subordinators: {while: IN, without: IN}  # "while staying away from X"
conjunctions: {and: CC, but: CC}     # SPEC 8.4: "but" joins like "and"
relative_pronouns: {that: WDT, which: WDT}
copulas: {is: VBZ, "'s": VBZ}             # "the box that's near the table"
possessives: {"'s": POS}                # "the robot's gripper"
sequence_words: {then: RB}              # see stage_adverbs (schema 2)
verb_particles: {back: RB}              # "go back to the table": a go verb, the particle, its PP
source_prepositions: {from: IN}         # "flee from the barrel": a leave verb, "from", its object
infinitive_markers: {to: TO}            # "turn to face the chair": a verb, "to", a second imperative
intensifiers: {right: RB}               # "go right next to the box": a verb, the intensifier, its PP

# Words addressing the robot at the start of an instruction ("robot, go to the
# box"); dropped before parsing like the politeness words, when a verb follows.
vocatives: [robot]

# Words dropped by the tokenizer before parsing (politeness).
ignored_words: [please, kindly]

# Requests outside SPEC section 3, recognised before any other check so the
# user hears what is unsupported and what to say instead. A rule matches a
# token sequence (`phrases`); with `unless_followed_by` it matches only when
# the next token is not one of those words (or the sentence ends).
out_of_scope:
  # Schema 2 understands stages (SPEC 8.2): this rule is kept without phrases so that it
  # replaces, by its name, the one a model saved before schema 2 carries in its lexicon.
  - what: a sequence of goals
    say: give the goals one after another with "then"
    phrases: []
  - what: picking up or carrying objects
    say: ask to reach or touch it instead (e.g. "touch the box" or "put your gripper near the box")
    phrases: [pick, picks, picking, pick up, grab, grabbing, carry, carrying, lift, lifting, grasp, grasping, take, fetch, drop, release]
  - what: turning without a landmark
    say: name what to face (e.g. "turn to the chair" or "face the table")
    phrases: [turn, turning, face left, face right, face back, look left, look right, look back]
    # "turn to the chair", "turn your base toward the table": a landmark, or a robot part, follows
    unless_followed_by: [to, toward, towards, your, its, yourself, the robot, the base, away]
  - what: turning without a landmark
    say: name what to face (e.g. "turn to the chair" or "face the table")
    phrases: [rotate, rotating, spin, spinning]
    unless_followed_by: [to, toward, towards]
  # Issue 23 (second hunt 6): "go around X" and "go left of X" name a landmark, so "without a landmark"
  # would be the wrong diagnosis. SPEC gives neither a meaning ("(a)round" before a place changes
  # nothing, 9.5; "pass left of X" passes it, 9.3): named as such, with the wordings that have one.
  - what: going around an object
    say: say where to end (e.g. "go behind the table" or "go to the far side of the table") or how to pass it (e.g. "go past the table" or "pass left of the table")
    phrases: [around the, around a, around an, around it, around them, around that, around this, around your,
              around both, around each, around any, around either, round the, round it]
  - what: a side of an object without saying whether to end there or pass it
    say: say "go to the left of the table" (or "to the right of") to end there, or "pass left of the table" (or "right of") to pass it on the way
    phrases: [go left of, move left of, drive left of, head left of, walk left of, go right of, move right of,
              drive right of, head right of, walk right of]
  - what: moving without a landmark
    say: name a place relative to an object (e.g. "go to the left of the table" or "move behind the chair")
    phrases: [forward, forwards, backward, backwards, straight, clockwise, counterclockwise,
              go left, move left, drive left]
  - what: moving without a landmark
    say: name a place relative to an object (e.g. "go to the left of the table" or "move behind the chair")
    phrases: [around]
    # SPEC 8.1: "go around 2 m from X" is "about 2 m from X": a stated distance puts it back in scope
    # (the parser checks for a number or qualifier after any rule with an `unless_followed_by` list)
    unless_followed_by: ["#num"]
  - what: moving without a landmark
    say: name a place relative to an object (e.g. "go to the left of the table" or "move behind the chair")
    phrases: [ahead]
    unless_followed_by: [of, and]    # SPEC 8.4: "the box ahead of you", "go ahead and touch X" (courtesy)
  - what: moving without a landmark
    say: name a place relative to an object (e.g. "go to the right of the table" or "move right next to the chair")
    phrases: [go right, move right, drive right]
    # "go right next to the box", "move right behind the chair": "right" only stresses the place
    unless_followed_by: [to, toward, towards, at, near, by, beside, next, close, behind, in, "on", far, away, clear, the]
  - what: moving back without a landmark
    say: name where to go (e.g. "return to the table" or "go behind the chair")
    phrases: [go back, move back, drive back, come back, head back, back up]
    # "go back to the table", "move back behind the chair": a place follows (any start of a PP)
    unless_followed_by: [to, toward, towards, at, near, by, beside, next, close, behind, in, "on", far, away, clear, the]
  - what: stopping or waiting
    say: give a goal to move to (e.g. "go to the box"); to stay put, give no instruction
    phrases: [halt, freeze, pause, stay here, stay still, stay put, stay there, stopping, waiting]
  - what: stopping or waiting
    say: give a goal to move to (e.g. "go to the box" or "wait next to the box"); to stay put, give no instruction
    phrases: [stop, wait]
    # SPEC 8.4: "wait next to X", "stop at X" mean go; "stop" alone stays out of scope
    unless_followed_by: [to, toward, towards, at, near, by, beside, next, close, behind, in, over, up, within, about,
                         around, the, "on"]
  - what: negated commands
    say: use "avoid X", "while staying away from X" or "without touching X"
    phrases: ["do n't", do not, never, not]   # the tokenizer splits "don't" into "do n't"
    # SPEC 8.4 negated places: "don't go near X", "do not approach X", "never touch X" are understood
    unless_followed_by: [go, get, come, move, walk, drive, run, head, approach, touch, bump, hit, tap, poke, contact]
  # Places SPEC section 4 has no relation for, named as such rather than as unknown words.
  - what: a place between, along, through, under or over objects
    say: name one place next to one object (e.g. "go near the red box", "go to the left of the table" or "go behind the chair")
    phrases: [between, in between, along, across, through, under, underneath, beneath, below, above,
              past, beyond, inside, on top of]
  - what: a side of an object as seen from the robot
    say: name the side in the object's own frame (e.g. "behind the table" or "to the left of the table"; drake-dcg scene gives each object's yaw), or a place relative to you ("the chair on your left")
    phrases: [far side, near side, other side, opposite side, far end, near end, as seen from, as you see it, from where you are]
  - what: a manner, speed or repetition of the motion
    say: leave it out, the robot plans its own speed and path, and give each goal once (e.g. "go to the red box")
    phrases: [quickly, slowly, fast, carefully, gently, lightly, twice, again]
  - what: timing
    say: leave the time out, the robot plans when it moves (e.g. "go to the red box")
    phrases: [seconds, minutes, secs, mins]
  - what: every object at once
    say: name the objects (e.g. "avoid the red box" or "touch the boxes"); the robot never touches an object it is not asked to touch
    phrases: [everything, anything, something, nothing, every, each, obstacles, obstacle]
  - what: a question
    say: give the robot a goal instead (e.g. "go to the red box"); `drake-dcg scene` lists what each object can be called
    phrases: [how many, how much, where is, where are, "where 's", what is, what are, "what 's"]

# ---------------------------------------------------------------------------
# Round 2 wording (SPEC 8.1 distances, 8.4 broader wording). Read by
# drake_dcg.language.normalize (courtesy, numbers, units) and by the grammar's
# distance rules (drake_dcg.language.distance); extend them with a user file.

# Courtesy and framing: dropped before parsing (SPEC 8.4: they add nothing).
# `leading` phrases are dropped only at the start of a sentence (after a greeting),
# `trailing` ones only at its end, `anywhere` ones wherever they stand.
courtesy:
  anywhere: [please, pls, plz, kindly, just, now, por favor]
  leading: [could you, can you, would you, will you, would you mind, could you please,
            i want you to, i need you to, i 'd like you to, i would like you to, i want to,
            let 's, go ahead and, hey robot, hi robot, hello robot, ok robot, okay robot,
            hey, hi, hello, ok, okay, robot, alright, so, good morning, good afternoon, good evening,
            hello there, hi there, hey there, i should like you to, would you be good enough to]
  trailing: [thanks, thank you, thank you very much, thanks a lot, cheers, for me, if you can,
             good boy, good girl, good robot, there is a good boy, there is a good girl, that is a good boy,
             that is a good girl, atta boy, attaboy, thank you kindly,
             # Southern US (s4_southern; language.colloquial_forms): "ya" for "you" in courtesy
             thank ya, thank ya kindly, thankee, much obliged, would ya, will ya, could ya, if ya would,

             if possible, now, if you please, gracias, merci, danke, bitte, grazie, obrigado, obrigada, per favore,
             s'il vous plait, muchas gracias, danke schon]
  # "would you mind going to the box": the -ing verb after these is read as its base form
  before_ing: [would you mind]

# Distances (SPEC 8.1). Units in metres per unit.
distance_units:
  m: 1.0
  metre: 1.0
  metres: 1.0
  meter: 1.0
  meters: 1.0
  cm: 0.01
  centimetre: 0.01
  centimetres: 0.01
  centimeter: 0.01
  centimeters: 0.01
  ft: 0.3048
  foot: 0.3048
  feet: 0.3048
  inch: 0.0254      # "within 8 inches" (blind2)
  inches: 0.0254
  yard: 0.9144      # British / US "about a yard from X" (blind14)
  yards: 0.9144
# Number words, read as numbers only before a unit ("two metres"; "a metre", "half a metre").
number_words: {one: 1, two: 2, three: 3, four: 4, five: 5, six: 6, seven: 7, eight: 8, nine: 9, ten: 10,
               a: 1, an: 1, half a: 0.5, half an: 0.5,
               a couple of: 2, couple of: 2}   # "a couple of metres" (blind14)
# What a phrase before or after the distance says about it: at_most (within D), at_least
# (D or more), about (D give or take 0.25 m). A distance with no qualifier reads as `about`
# after go verbs and `at_least` after stay/keep: the model learns which from the corpus.
distance_qualifiers:
  within: at_most
  less than: at_most
  no more than: at_most
  at most: at_most
  no further than: at_most
  no farther than: at_most
  closer than: at_most
  at least: at_least
  more than: at_least
  further than: at_least
  farther than: at_least
  about: about
  roughly: about
  approximately: about
  around: about               # SPEC 8.1: "around 2 m from X"
  or more: at_least           # after the distance: "2 m or more from X"
# Words joining a distance to its landmark ("within 1 m of X", "2 m away from X").
distance_prepositions:
  of: {tags: [IN]}
  from: {tags: [IN]}
  to: {tags: [TO]}
  away from: {tags: [RB, IN]}

# Words a go verb may put before a stated distance ("get to about 1.5 m from X", "drive over
# to within 2 m of X"): they add nothing to the distance. ("up to 2 m" is not listed: it reads
# as "at most".) {phrase: tags, one per word}
distance_leads: {to: TO, "over to": RB TO}

# Pronouns standing for an object named before them (SPEC 8.4): "go to the red box and touch
# it" (the object named last), "them" (the objects of the last conjoined noun phrase).
pronouns: {it: PRP, them: PRP, that: PRP}
# "one" after describing words takes the type of the object phrase before it ("go to the red
# box, then the blue one"), or any type when there is none ("face the blue one").
one_nouns: {one: NN}

# Negated places (SPEC 8.4): "don't / do not / never" before a go, approach or touch verb.
negation_auxiliaries: {do: MD}
negation_particles: {"n't": RB, not: RB, never: RB}
# "bump into X", "without bumping into the chairs" (SPEC 8.4): a touch verb's particle before its object
touch_particles: {into: IN}

# Robot-relative places of an object (SPEC 8.4), from the bearing b of its centre in the
# robot's base frame at the start: front |b| <= 60, back |b| >= 120, left 15 <= b <= 165,
# right -165 <= b <= -15. A describing phrase after the noun: "the bottle in front of you".
bearings:
  in front of you: front
  ahead of you: front
  in front of the robot: front
  behind you: back
  behind the robot: back
  on your left: left
  to your left: left
  on the left: left
  on your left side: left
  on your right: right
  to your right: right
  on the right: right
  on your right side: right
# A robot-relative place as a describing word before the noun (families branch, docs/semantics.md):
# "the left white chair" is "the white chair on the left" (the bearing phrase given here).
position_adjectives: {left: on the left, right: on the right}
# Superlatives relative to a landmark (SPEC 8.4): "the box nearest (to) the chair", "the box
# farthest from the sink": among the boxes, by the distance from the box's centre to the
# landmark's footprint (min or max).
landmark_superlatives:
  nearest: min
  nearest to: min
  closest to: min
  nearer to: min
  closer to: min
  farthest from: max
  furthest from: max
  farther from: max
  further from: max

# Serial verbs and introducing sentences (SPEC 8.4): "reach out and touch X"; "see the green
# cone? go touch it", "there is a white chair over there. face it."
serial_particles: {out: RP}
# phrase: its tags, one per word, in one string (a string: lexicon merging unites lists)
introducers: {see: VB, look: VB, notice: VB, "there is": EX VBZ, "there 's": EX VBZ,
              "do you see": VBP PRP VB, "you see": PRP VB}
intro_places: {"over there": RB RB, "there": RB, "here": RB}

# Plurals and counts (SPEC 8.4): "the cones", "both boxes", "the two chairs" are every object
# that fits (a stated count must match). Plurals are regular unless listed here.
plurals: {shelf: shelves}
counts: {both: 2, two: 2, three: 3, four: 4, five: 5}

# Motion (SPEC 8.4): "the moving box" has a non-zero velocity, "the still / stationary box" not.
motion_adjectives: {moving: moving, still: still, stationary: still}

# Comparatives over a plural (SPEC 8.4): "the taller of the two chairs".
partitives: {of: IN}

# ---------------------------------------------------------------------------
# Schema 2 (SPEC 8.2, 8.3): stages and alternatives. The grammar's block of the
# same name uses these words; drake_dcg.language.structure turns a parse into
# stages x alternatives of single-goal trees. Entries are {phrase: tags}, one
# Penn tag per word ("after that": IN DT).
stage_adverbs:            # between two stages: "go to X, then (to) Y"
  then: RB
  afterwards: RB
  afterward: RB
  finally: RB
  lastly: RB
  later: RB
  subsequently: RB
  after that: IN DT
  after this: IN DT
  after which: IN WDT
stage_next: {next: RB}    # only before a verb: "next to X" stays a place
stage_first: {first: RB, firstly: RB, "first of all": RB IN DT}
stage_after: {after: IN, once: IN}     # "after touching X, go to Y"; "once you reach X, face Y"
stage_before: {before: IN}             # "before going to X, face Y": the before-clause is done first
subject_pronouns: {you: PRP}           # "before you go to X"
disjunctions: {or: CC}
either_words: {either: CC}             # "either X or Y"
exception_words:                       # "any box except the red one"
  except: IN
  except for: IN IN
  but: CC
  besides: IN
  other than: JJ IN
  apart from: RB IN
  excluding: VBG
indifference:                          # "X or Y, whichever": adds nothing to the alternatives
  whichever: WDT
  whichever one: WDT NN
  whichever is closer: WDT VBZ JJR
  whichever is nearer: WDT VBZ JJR
  does n't matter which: VBZ RB VB WDT
  no matter which: DT NN WDT
  either one: DT NN
  either is fine: DT VBZ JJ
  any of them: DT IN PRP
indefinite_determiners: {a: DT, an: DT, any: DT}   # "a box": every fitting box is an alternative

# Advice for a known word that stands where the grammar cannot take it: the parser adds it to
# its "cannot follow" message (drake_dcg.language.parser._diagnose) instead of listing what may
# come. `word: advice` is for the word itself; `word: {next_word: advice}` for the word after it
# ("the left chair": a side used as a describing word).
# Chat spellings: for an unknown word below, the message suggests the words it stands for
# instead of the nearest spelling ("ur": did you mean "your"?, not "or"). Only a suggestion:
# SPEC 8.4 corrects no word silently. A user file may add more, or make one a real word.
spellings:
  ur: your
  u: you
  n: and
  thx: thanks
  ty: thank you
  dont: "don't"
  thats: that is
  plz: please
  nxt: next
  frnt: front
  bhind: behind
  b4: before

usage_hints:
  whichever: '"whichever" only ends a choice ("touch the red box or the blue crate, whichever"); to pick one object by a property, name the property, e.g. "touch the closest box"'
  here: '"here" and "there" name no place the robot knows; name an object instead, e.g. "go to the red box"'
  there: '"here" and "there" name no place the robot knows; name an object instead, e.g. "go to the red box"'
  one: 'to let the robot choose, say "any box" or "a box"; "one" follows describing words or comes before a place ("the red one", "the one on your left")'
  "'s": 'a side of an object is said with "of", e.g. "go to the left of the red box"'
  left: {next_word: '"left" is a side of an object ("to the left of the chair") or of the robot ("the chair on your left"), as in "the left chair"'}
  right: {next_word: '"right" is a side of an object ("to the right of the chair") or of the robot ("the chair on your right"), as in "the right chair"'}
  front: {next_word: '"front" is a side of an object ("in front of the chair"); for an object ahead of the robot say "the chair in front of you"'}
  back: {next_word: '"back" is a side of an object ("the back of the chair"); for an object behind the robot say "the chair behind you"'}
  by: {next_word: '"by" names a place next to an object ("by the table"), not a margin; a distance to keep is said with "from", e.g. "while keeping at least 0.8 m from the crate"'}
  far: '"far" takes "from" ("go far from the cone"); for the one farthest from the robot say "the farthest cone"'
  other: '"other" names no object by itself: describe the one you mean (e.g. "the red chair" or "the chair on your right")'
  first: '"first" orders goals ("first go to the sink, then face the fridge"); to pick an object, describe it (e.g. "the closest box")'

# ---------------------------------------------------------------------------
# Round 3 front end (SPEC 9.4, 9.5, 9.6), read by drake_dcg.language.normalize before
# the parser sees the words. Phrases are token sequences as the tokenizer gives them
# ("I'd" is "i 'd", "don't" is "do n't", "w/o" is "w / o"). Replacements are plain text.
front_end:
  # Clitics expanded (SPEC 9.4); "'s" only after the words listed in `is_after` (after a
  # noun it is the possessive: "the robot's gripper"); "n't" stays (the grammar reads it).
  contractions:
    "'re": are
    "'m": am
    "'ve": have
    "'ll": will
    "'d": would
    "'s": is
    "let 's": let us
    # the same, typed without the apostrophe (unambiguous: none of these is another word)
    dont: "do n't"
    doesnt: "does n't"
    didnt: "did n't"
    isnt: "is n't"
    arent: "are n't"
    thats: that is
    whats: what is
    im: i am
    ive: i have
    youre: you are
    theres: there is
    "ca n't": can not
    "wo n't": will not
  is_after: [it, that, what, where, there, here, who, he, she, how, which]
  # Typing abbreviations: lexicon entries, not corrections (SPEC 9.5).
  abbreviations:
    u: you
    ur: your
    w: with
    "w /": with
    "w / o": without
    wo: without
    thx: thanks
    ty: thanks
    tx: thanks
    pls: please
    plz: please
    pl0x: please
    "n": and
    "&": and
    thru: through
    btwn: between      # "go btwn fridge and sink" (s3_nurse)
    b4: before
    cuz: because
    coz: because
    bc: because
    bcuz: because
    whilst: while      # British spelling (blind13)
    approx: about      # "approx. 0.5 m" (blind13): SPEC 8.1's "about D"
  # Framing that asks is the request itself (SPEC 9.4); dropped at the start, not listed.
  framing: [it would be great if you could, it would be nice if you could, i would like you to,
            i would like you to please, i would love you to, i would love it if you could,
            let us, let us just, we will, we are going to, you are going to, you will, you should,
            you must, you can, you could, you need to, you have to, please to, please can you,
            please could you, please would you, would you please, can you please, could you please,
            do you mind, would you be so kind as to, be so kind as to, kindly, to]
  # Learners' English read as meant (SPEC 9.4; a closed list, like 8.4's).
  rewrites:
    you are going to go: go
    you are going: go
    you will go: go
    you go: go
    near of: near
    close of: close to
    nearby: near
    next of: next to
    behind of: behind
    in front from: in front of
    in the front of: in front of
    at the left from: at the left of
    at the right from: at the right of
    to the left from: to the left of
    to the right from: to the right of
    at left of: at the left of
    at right of: at the right of
    in direction of: toward
    in the direction of: toward
    go in direction of: go toward
    # SPEC 9.6 avoidance wording: one reading, proximity(base, X, path, inverted) only
    without going near: while staying away from
    without getting near: while staying away from
    without coming near: while staying away from
    without going close to: while staying away from
    without getting close to: while staying away from
    without coming close to: while staying away from
    without getting too close to: while staying away from
    without going too close to: while staying away from
    without coming too close to: while staying away from
    without going within: while staying at least
    without getting within: while staying at least
    do n't go within: stay at least
    do not go within: stay at least
    do n't get within: stay at least
    do not get within: stay at least
    but not coming close to: while staying away from
    not coming close to: while staying away from
    but not going near: while staying away from
    not going near: while staying away from
    not near of: while staying away from
    but not near: while staying away from
    not near: while staying away from
    but not touching: without touching
    not touching: without touching
    but not hit: without touching
    not hit: without touching
    not hitting: without touching
    turn for look at: face
    turn yourself for look at: face
    turn you for look at: face
    be facing to: face
    be facing: face
    turn and face: face
    turn around and face: face
    turn round and face: face
    turn around to face: face
    swing by: go by
    pull up to: go up to
    pull up next to: go next to
    hop over to: go over to
    turn around and look at: face
    turn and look at: face
    turn round and look at: face
    spin around and face: face
    spin round and face: face
    spin and face: face
    spin around and look at: face
    spin around to face: face
    in between: between
    take care not to: "do n't"
    be careful not to: "do n't"
    careful not to: "do n't"
    anywhere near: near
    round behind: behind
    around behind: behind
    round in front of: in front of
    right-hand: right
    left-hand: left
    round to: to
    around to: to
    # SPEC 9.5: "(a)round" before a place changes nothing, also without "to" ("go around the back of X")
    around the back of: to the back of
    round the back of: to the back of
    around the front of: to the front of
    round the front of: to the front of
    around the far side of: to the far side of
    round the far side of: to the far side of
    around the other side of: to the other side of
    round the other side of: to the other side of
    until the: to the
    till the: to the
    up until the: to the
    at the end: finally
    at last: finally
    and at the end: and finally
  # Words that add no goal (SPEC 9.4): skipped and reported as ignored.
  hedges: [also, just, now, must, should, maybe, perhaps, a little, a bit, actually, really, simply,
           please just, asap, right away, straight away, if you would, as well,
           # the way a path requirement already holds (issue 21: recurring in blind2-7)
           on the way, on your way, on the way there, along the way, the whole way, all the way,
           the entire way, the whole time, at the moment, whatever it is]
  # Words that carry no goal at all (fillers of speech, chat interjections): the parser may skip
  # each one inside its chart at a cost (a reading that uses a word costs less), and every word
  # skipped is reported as ignored. Only these words are ever skipped: a content word never is.
  goal_free: [um, umm, ummm, uh, uhh, uhm, er, erm, hmm, hm, mm, ah, oh, eh, yo, ngl, rn, lol, lmao, lmfao,
              rofl, fr, frfr, tho, though, lowkey, highkey, bruh, bro, dude, tbh, imo, imho, btw, haha, hehe,
              yay, wow, omg, okay, ok, alright, so, well, like, yeah, yea, yep, k, kk, smh, xd, sorry,
              oops,
              # address terms and calls people open or close a request with ("sugar, go to the fridge",
              # "go to the sink, buddy", "good boy"): they name the robot, not a goal
              sugar, honey, hon, hun, buddy, bud, pal, sweetie, sweetheart, darling, dear, luv, boss, chief,
              partner, pardner, champ, kiddo, babe, sir, maam, fella, hiya, howdy, oi, yall, "y'all", hey, listen,
              # discourse particles of Indian, Singapore / Mandarin-L1 and Australian English (issue 21, s3 probes)
              yaar, ji, na, lah, la, leh, lor, ya, mate, righto, xiexie,
              # address terms of the session-4 probes (Southern US, kitchen): they name the robot, not a goal
              baby, shug, chef, darlin, sweetpea, sonny]
  # A chat interjection after the request opens a comment to its end ("..., lol long trip",
  # "... im starving", "... omg its not that hard"): ignored and reported like a reason, refused
  # when it names an object (SPEC 9.4's reasons rule).
  comment_openers: [lol, lmao, lmfao, rofl, omg, wow, smh, haha, hehe, ugh, i am, i do n't, i do not, i have,
                    i need, i want to, i want, i wanna, i 'm]
  # Homophones of dictation read as the word meant where the typed word cannot stand: "too" / "two"
  # before a determiner is "to"; "read" between a determiner and a noun is "red". Reported.
  homophones:
    too: {read: to, before: determiner}
    two: {read: to, before: determiner}
    read: {read: red, between: [determiner, noun]}
  # Texting shorthand for a word, read where no unit follows and a place or object does; reported.
  digit_words:
    "2": to
    "4": for
  # Self-corrections between two noun phrases: the later one stands ("the red box no wait the blue one").
  self_corrections: [no wait, no no, no sorry, sorry i mean, i mean, sorry, or rather, no i mean, wait no,
                     actually no, no actually, oops, i meant, "no"]
  # Manner: speed factor (0.5 halves the speed limits); 1.0 is ignored and reported.
  manner:
    slowly: 0.5
    slow: 0.5
    gently: 0.5
    carefully: 0.5
    careful: 0.5
    be careful: 0.5
    take it slow: 0.5
    nice and slow: 0.5
    # Southern / spoken US: an adjective as the manner adverb, "real" as its intensifier (s4_southern)
    real gentle: 0.5
    nice and gentle: 0.5
    real gently: 0.5
    real slow: 0.5
    real slowly: 0.5
    real careful: 0.5
    real carefully: 0.5
    nice and easy: 0.5
    easy does it: 0.5
    real quick: 1.0
    real fast: 1.0
    quickly: 1.0
    quick: 1.0
    fast: 1.0
    faster: 1.0
    quietly: 1.0
    smoothly: 1.0
    safely: 1.0
    asap: 1.0
  # A reason or comment after the request runs from one of these to the end of the instruction.
  # `reasons_subject`: only when a subject pronoun follows ("so i can ...", not "so").
  reasons: [because, cause, since, so that, in order to, if there is room, if there is space, if it fits, if you can fit, to get a better look, to have a look,
            to take a look, to see better, for a better look, as we, as i]
  reasons_subject: [so]
  subjects: [i, we, you, they, he, she, it]
  # A question (SPEC 9.4): the robot takes instructions.
  question_openers: [what, where, which, who, whose, why, how, is there, are there, is it, is the, are the,
                     does, did, was, were]
  # Verbs of things the robot cannot do to objects (SPEC 9.4), with their other forms.
  cannot_do: {push: push, pushes: push, pushing: push, shove: shove, shoving: shove, open: open,
              opening: open, close: close, closing: close, shut: shut, shutting: shut, kick: kick,
              kicking: kick, roll: roll, rolling: roll, throw: throw, throwing: throw, toss: toss,
              tossing: toss, pull: pull, pulling: pull, drag: drag, dragging: drag, knock: knock,
              knocking: knock, flip: flip, spin: spin, turn on: turn on, turn off: turn off, switch on: switch on,
              switch off: switch off, clean: clean, wash: wash,
              # Australian "chuck" is throwing, except "chuck X on Y" (put, language.regional_forms)
              chuck: chuck, chucking: chuck, hurl: hurl, hurling: hurl}
  # Words after which a stationary request joins the stage before it ("when you get there, face X").
  arrival: [when you get there, once you get there, when you are there, once you are there,
            when you reach it, once you reach it, when you arrive, once you arrive, as soon as you get there,
            as soon as you arrive, when there, once there, when you get to it, once you get to it,
            after you get there, after that when you get there, once you have done that,
            when you have done that, after you have done that, once you are done]
  in_order: [in that order, one after the other, one after another, in this order, in order]
  # Formal / procedural and British everyday wording (language.register_forms, docs/language.md):
  # `rewrites` are read as the words given (each one reported: "read 'orient toward' as 'turn
  # toward'"), `skips` add nothing to the goal (reported as ignored). Phrases as the tokenizer
  # gives them ("don't" is "do n't").
  register:
    rewrites:
      # go (SPEC 3's go verbs): formal and British ways to say it
      position yourself: go
      position the robot: go
      position your base: go
      get yourself: get
      park yourself: park
      park up: park
      make your way to: go to
      make your way over to: go over to
      make your way back to: go back to
      relocate to: go to
      relocate yourself to: go to
      relocate: move
      shift: move
      retreat from: move away from
      pop over: go over
      pop round: go round
      pop across: go over
      pop along to: go to
      pop back: go back
      nip over: go over
      nip round: go round
      nip across: go over
      nip back: go back
      nip: go
      # face
      orient yourself toward: turn toward
      orient yourself towards: turn toward
      orient yourself to face: face
      orient yourself to: turn to
      orient toward: turn toward
      orient towards: turn toward
      orient to face: face
      orient to: turn to
      orientate toward: turn toward
      orientate towards: turn toward
      rotate to face: face
      rotate toward: turn toward
      rotate towards: turn toward
      ensure you are facing: face
      ensure that you are facing: face
      ensure you face: face
      make sure you are facing: face
      make sure that you are facing: face
      make sure you face: face
      have a look at: look at
      take a look at: look at
      have a gander at: look at
      # touch
      make contact with: touch
      making contact with: touching
      come into contact with: touch
      coming into contact with: touching
      contact either object: touch them
      touch either object: touch them
      hit either object: hit them
      # negation said formally
      do not contact: do not touch
      do n't contact: do n't touch
      never contact: never touch
      do not approach within: stay at least
      do n't approach within: stay at least
      do not come within: stay at least
      do n't come within: stay at least
      never come within: stay at least
      never go within: stay at least
      under no circumstances: do not
      on no account: do not
      mind you do n't: do n't
      mind you do not: do not
      mind not to: do n't
      # places: sides, the start, the robot's own view (SPEC 9.1, 9.2)
      to the rear of: to the back of
      at the rear of: at the back of
      the rear side of: the back side of
      the rear of: the back of
      left hand side: left side
      right hand side: right side
      left-hand side: left side
      right-hand side: right side
      your starting position: the start
      your start position: the start
      the start position: the start
      the starting position: the start
      your initial position: the start
      the initial position: the start
      your original position: the start
      the start point: the start
      the start location: the start
      your starting location: the start
      back here where you started: back to where you started
      here where you started: to where you started
      as seen from your current position: as you see it
      as seen from your present position: as you see it
      as seen from your current location: as you see it
      as seen from your present location: as you see it
      as seen from your position: as you see it
      as seen from your start position: as you see it
      as seen from your starting position: as you see it
      as viewed from your current position: as you see it
      as viewed from your present position: as you see it
      as viewed from your current location: as you see it
      as viewed from your present location: as you see it
      as viewed from your position: as you see it
      as viewed from your start position: as you see it
      as viewed from your starting position: as you see it
      as viewed from the start: as you see it
      as seen from the start: as you see it
      as viewed from here: as you see it
      seen from your current position: as you see it
      viewed from your current position: as you see it
      the side furthest from your current position: as you see it
      the side farthest from your current position: as you see it
      the side furthest from you: as you see it
      the side farthest from you: as you see it
      the side away from you: as you see it
      the side facing away from you: as you see it
      # British nouns read as the word a scene's names use ("the black worktop" is black_counter, SPEC 8.4)
      worktop: counter
      worktops: counters
      work surface: counter
      # compound nouns of furniture: the head noun names the type
      coffee table: table
      dining table: table
      kitchen table: table
      side table: table
      kitchen counter: counter
      kitchen worktop: counter
      kitchen sink: sink
      office chair: chair
      armchair: chair
      # manipulation verbs said formally (SPEC 9.8's pick up / put / move X to Y)
      retrieve: pick up
      remove: take
      hang on to: hold
      hold on to: hold
      hang onto: hold
      hold onto: hold
      deposit: put
      transfer: move
    # courtesy and tags at the end, British everyday (blind14): dropped before every reader, unlisted
    # (SPEC 8.4 absorbs courtesy): "pop over to the fridge will you", "pick the bottle up for us love"
    trailing: [will you, would you, could you, can you, love, mate, ta, ta very much, cheers mate, cheers love,
               ta love, thanks love, thanks mate, for us, mind, pet, duck, if you would, please love, ta mate]
    skips: [under any circumstances, at all times, throughout, throughout the motion, throughout the manoeuvre,
            throughout the maneuver, throughout the route, during the motion, at every point, directly,
            immediately, nowt heavy, nothing heavy, nothing too hard, nowt too hard, a wee bit]

# ---------------------------------------------------------------------------
# Learners' English (SPEC 9.4, issue 21; read by drake_dcg.language.learner_forms, which owns
# this section). `words`: a few words of the learner's first language, by language, read as the
# English word given (reported: "read 'Tisch' as 'table'"); "" drops a courtesy word (reported as
# ignored). A word is listed, never guessed: one not here stays an unknown word (SPEC 9.5).
# English words (Dose, Regal, Tonne, Ball ...) are not listed: they would change English text.
learners:
  words:
    German:
      tisch: table
      kiste: crate
      karton: box
      stuhl: chair
      kühlschrank: fridge
      kuehlschrank: fridge
      waschbecken: sink
      spüle: sink
      flasche: bottle
      rohr: pipe
      kegel: cone
      hütchen: cone
      fass: barrel
      becher: cup
      tasse: cup
      theke: counter
      würfel: cube
      greifer: gripper
      rote: red
      roten: red
      grün: green
      grüne: green
      grünen: green
      blau: blue
      blaue: blue
      blauen: blue
      gelb: yellow
      gelbe: yellow
      gelben: yellow
      schwarz: black
      schwarze: black
      weiß: white
      weiss: white
      weiße: white
      bitte: ""
      danke: ""
      bitte schön: ""
      danke schön: ""
    Spanish:
      mesa de madera: wood table
      mesa: table
      caja: box
      cajas: boxes
      silla: chair
      sillas: chairs
      sofá: sofa
      nevera: fridge
      frigo: fridge
      frigorífico: fridge
      fregadero: sink
      botella: bottle
      tubo: pipe
      cono: cone
      conos: cones
      barril: barrel
      pelota: ball
      martillo: hammer
      taza: cup
      vaso: cup
      lata: can
      estantería: shelf
      estante: shelf
      encimera: counter
      mostrador: counter
      bloque: block
      pinza: gripper
      lejos de: far from
      lejos: far
      cerca de: near
      rojo: red
      roja: red
      verde: green
      azul: blue
      amarillo: yellow
      amarilla: yellow
      naranja: orange
      morado: purple
      morada: purple
      blanco: white
      blanca: white
      negro: black
      negra: black
      por favor: ""
      gracias: ""
      vale: ""
    French:
      boîte: box
      caisse: crate
      chaise: chair
      canapé: couch
      frigo: fridge
      réfrigérateur: fridge
      évier: sink
      bouteille: bottle
      tuyau: pipe
      cône: cone
      tonneau: barrel
      balle: ball
      marteau: hammer
      tasse: cup
      canette: can
      étagère: shelf
      comptoir: counter
      pince: gripper
      rouge: red
      vert: green
      verte: green
      bleu: blue
      bleue: blue
      jaune: yellow
      noir: black
      noire: black
      blanc: white
      blanche: white
      s'il vous plaît: ""
      s'il vous plait: ""
      s'il te plaît: ""
      merci: ""
  # Phrases that add no goal in learners' English, dropped and reported as ignored:
  # "keep all the time 1 m distance from X" (how a path requirement already holds).
  ignored: [all the time, the all time, every time, at every moment]

# ---------------------------------------------------------------------------
# Regional and L1 wording (SPEC 9.4, issue 21; read by drake_dcg.language.regional_forms, which
# owns this section; docs/semantics.md, "l1: regional and L1 forms", lists the probe families).
# Phrases as the tokenizer gives them ("don't" is "do n't").
regional:
  # read as the words given, each one reported ("read 'revert back to' as 'go back to'")
  rewrites:
    # Indian English: "revert" is "go back", "the starting place" the start (SPEC 9.2)
    revert back to: go back to
    revert to: go back to
    reverting back to: go back to
    reverting to: go back to
    # Indian English spelling: "keep atleast 1 m from X"; "keep distance from X" keeps away from it
    atleast: at least
    # (not "..., keeping distance from X" after a list: SPEC 9.4 gives it to the last stage only,
    # where the s3_indian tester meant the whole way)
    keep distance from: keep away from
    revert back: go back
    the starting place: the start
    your starting place: the start
    # Australian: "duck over to" is a quick "go over to"; "go sit by X" waits there (SPEC 8.4: go)
    duck over to: go over to
    duck across to: go over to
    duck round to: go round to
    duck back to: go back to
    duck to: go to
    go sit: go
    # "don't go bumping it": the negated verb itself (SPEC 8.4's "don't hit X")
    do n't go bumping: do n't bump
    do n't go hitting: do n't hit
    do n't go knocking: do n't knock
    do n't go touching: do n't touch
    # "heaps of room round the ball": keep well clear of it (SPEC 9.6's avoidance wording)
    heaps of room round: while staying away from
    heaps of room around: while staying away from
    # "come back where you started" (SPEC 9.2: the start)
    back to where you started: back to the start
    back where you started: back to the start
    go and sit: go
    chuck a look at: look at
    have a squiz at: look at
    # turning where it stands (register_forms reads "don't move" with a face as SPEC 9.2's "stay where you are")
    there is no need to move anywhere: do n't move
    there is no need to move: do n't move
    no need to move anywhere: do n't move
    no need to move: do n't move
    no need move: do n't move
    # Mandarin L1: "turn face to X" / "turn look at X" is "face X" (SPEC 9.4's "turn and face X")
    turn face to: face
    turn look at: look at
    back to here: back here
    # "lastly / finally come back here" is "then come back here" (the grammar reads a return to
    # the start after "then" only; s3_mandarin "..., lastly come back to here")
    lastly come back to here: then come back here
    lastly go back to here: then go back here
    lastly come back: then come back
    lastly go back: then go back
    finally come back: then come back
    finally go back: then go back
    # French L1: "revenir à" ("come back at the start"), "à côté de" without "to" ("go next the
    # table"), "rester" ("rest at 0.5 m of X"). Not "approach (you) of X": its "and stop D from it"
    # reads as SPEC's labels do (near X and D from it), which the s3_french tester did not mean
    back at the start: back to the start
    passing not near of: while staying away from
    passing not near: while staying away from
    pass not near of: while staying away from
    pass not near: while staying away from
    back at start: back to the start
    go next the: go next to the
    rest at: stop at
    # Indian English: "(back) to where you are standing (now)" is the start (SPEC 9.2); "just turn
    # only" turns where it stands (register_forms' "turn in place")
    where you are standing now: the start
    where you are standing: the start
    just turn only: turn in place
    turn only: turn in place
  # framing that asks, dropped at a clause's start when a verb the robot does follows (not listed)
  framing: [please help me to, please help me, help me to, help me, can you help me to, can you help me,
            i want you to, i want to, i want, i need you to, reckon you could, reckon you can,
            i reckon you could]
  # phrases that add no goal: ignored and reported
  skips: [kindly do the needful, do the needful, hang a left and, hang a right and, hang a left then,
          hang a right then, a little bit]
