# Smoke config: merged over config.yaml by tests/test_pipeline.py; every size shrunk.
