"""Speed benchmarks behind `drake-dcg bench NAME`: each module has main(argv) and prints figures as ratios to a baseline measured in the same run."""
