// The schema the job queue needs (store schema 10), for the queue's tests.
#pragma once

#include <string>

#include "cyclo/service/pg.h"

namespace cyclo::test {

inline void create_queue_schema(const std::string& uri) {
  service::pg::Connection db(uri);
  db.exec_script(R"sql(
CREATE TABLE jobs (
  id         TEXT COLLATE "C" PRIMARY KEY,
  kind       TEXT NOT NULL,
  state      TEXT NOT NULL CHECK (state IN ('queued', 'running', 'succeeded', 'failed', 'cancelled')),
  progress   DOUBLE PRECISION NOT NULL DEFAULT 0,
  created_at TEXT NOT NULL,
  updated_at TEXT NOT NULL,
  request    TEXT NOT NULL,
  result     TEXT,
  error      TEXT
);
ALTER TABLE jobs ADD COLUMN chunk_count INTEGER NOT NULL DEFAULT 1;
ALTER TABLE jobs ADD COLUMN owner TEXT;
ALTER TABLE jobs ADD COLUMN replicas TEXT;
CREATE TABLE job_chunks (
  job_id           TEXT COLLATE "C" NOT NULL REFERENCES jobs (id) ON DELETE CASCADE,
  idx              INTEGER NOT NULL,
  state            TEXT NOT NULL DEFAULT 'queued' CHECK (state IN ('queued', 'running', 'done', 'failed')),
  lease_owner      TEXT,
  lease_expires_at TIMESTAMPTZ,
  attempts         INTEGER NOT NULL DEFAULT 0,
  points           INTEGER,
  done_by          TEXT,
  result           TEXT,
  error            TEXT,
  PRIMARY KEY (job_id, idx)
);
CREATE INDEX job_chunks_by_state ON job_chunks (state, lease_expires_at);
)sql");
}

}  // namespace cyclo::test
