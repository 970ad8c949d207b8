-- A database written by `nrev run --shard K/N` holds only shard K of N of its study.
ALTER TABLE studies ADD COLUMN shard_index INTEGER;
ALTER TABLE studies ADD COLUMN shard_count INTEGER;
