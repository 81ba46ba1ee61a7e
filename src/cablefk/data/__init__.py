"""The dataset: IK layer sweeps, settled shards and their merge and split, the table's columns and
kept rule."""
