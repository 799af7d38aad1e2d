# Run logs (docs/logs.md). log.mcap is written in chunks; each closed chunk is flushed to disk, so a
# killed run loses at most the chunk in progress.
mcap:
  chunk_bytes: 262144   # close a chunk at this size (~0.1 s of a 1 kHz run)
  chunk_max_s: 0.5      # ... or when it spans this much log time (slow runs still flush)
  compression: zstd     # zstd | none: each chunk is compressed when it closes
  zstd_level: 1         # -7 (fastest, larger) .. 19 (smallest, slow); 1: 3 costs 2x for 2% less
