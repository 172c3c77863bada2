"""Corpora for training and evaluating the grounding models.

`generate(name, out)` writes corpus "A" (the paper's first corpus: 8
constraint-set templates x 16 scenes x 3 instructions) or "B" (every SPEC
section 5 row, conjunctions, relational and superlative NPs, path windows,
gripper relations, both robots) as JSON Lines; `train(corpus, out_dir)` fits
and saves a grounding model on it.
"""
from drake_dcg.corpus.generator import CORPORA, GenerationError, corpus_stats, generate, generate_examples
from drake_dcg.corpus.io import CorpusFormatError, load_examples, read_jsonl, write_jsonl
from drake_dcg.corpus.splits import split
from drake_dcg.corpus.training import TrainingError, train

__all__ = ["CORPORA", "CorpusFormatError", "GenerationError", "TrainingError", "corpus_stats", "generate",
           "generate_examples", "load_examples", "read_jsonl", "split", "train", "write_jsonl"]
