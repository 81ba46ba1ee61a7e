# Smoke config: merged over config.yaml by tests/test_pipeline.py; every size shrunk.
seed: 7                 # a different seed than the paper's run: the smoke run must not depend on it
