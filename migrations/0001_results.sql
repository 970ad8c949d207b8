-- nrev results database. One row per study, per run (an invocation of `nrev run`), per
-- sample (its inputs, written when the study is created) and per result.

CREATE TABLE studies (
    id            INTEGER PRIMARY KEY,
    name          TEXT    NOT NULL UNIQUE,
    spec_toml     TEXT    NOT NULL,          -- the job file as written
    spec_hash     TEXT    NOT NULL,          -- SHA-256 of what affects results
    seed          INTEGER NOT NULL,
    model         TEXT    NOT NULL,
    solver        TEXT    NOT NULL,
    design        TEXT    NOT NULL,
    n_samples     INTEGER NOT NULL,
    input_names   TEXT    NOT NULL,          -- JSON array, the order of samples.inputs
    output_names  TEXT    NOT NULL,          -- JSON array, the order of results.outputs
    created_at    TEXT    NOT NULL,
    finished_at   TEXT,                      -- set when no sample is pending
    nrev_version  TEXT    NOT NULL,
    git_revision  TEXT,
    host          TEXT    NOT NULL
);

CREATE TABLE runs (
    id            INTEGER PRIMARY KEY,
    study_id      INTEGER NOT NULL REFERENCES studies(id),
    started_at    TEXT    NOT NULL,
    finished_at   TEXT,
    nrev_version  TEXT    NOT NULL,
    git_revision  TEXT,
    host          TEXT    NOT NULL,
    threads       INTEGER NOT NULL,
    command       TEXT    NOT NULL
);

CREATE TABLE samples (
    study_id      INTEGER NOT NULL REFERENCES studies(id),
    sample_index  INTEGER NOT NULL,
    inputs        TEXT    NOT NULL,          -- JSON object {input name: value}
    PRIMARY KEY (study_id, sample_index)
) WITHOUT ROWID;

CREATE TABLE results (
    study_id      INTEGER NOT NULL,
    sample_index  INTEGER NOT NULL,
    run_id        INTEGER NOT NULL REFERENCES runs(id),
    status        TEXT    NOT NULL CHECK (status IN ('ok', 'failed')),
    outputs       TEXT,                      -- JSON object {output name: value}; NULL if failed
    error         TEXT,                      -- why it failed
    wall_time_s   REAL    NOT NULL,
    PRIMARY KEY (study_id, sample_index),
    FOREIGN KEY (study_id, sample_index) REFERENCES samples(study_id, sample_index)
) WITHOUT ROWID;
