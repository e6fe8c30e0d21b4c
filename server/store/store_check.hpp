#pragma once
// What the server checks in its store file before using it (PRAGMA quick_check, the schema version, the job id
// sequence), and moving a damaged file aside.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace nnm::store {

// PRAGMA user_version of the store; 0 is a new file, or a store written before versions were recorded (the same
// tables as version 1).
constexpr int kSchemaVersion = 1;

struct StoreInspection {
  std::optional<std::string> damage;  // why the file cannot be trusted; nullopt when it passed every check
  std::int64_t last_job_id = 0;       // the largest job id it knows (its sequence or its rows) when undamaged
};

// Checks an existing store file. Throws StoreError when it is a newer schema than kSchemaVersion (not damage: a newer
// nnm's store, which must not be moved aside).
StoreInspection inspect_store(const std::filesystem::path& file);

// The largest job id a damaged file still shows, if any can be read from it.
std::optional<std::int64_t> salvage_last_job_id(const std::filesystem::path& file);

// Renames the file and its -wal and -shm to <file>.damaged-<UTC time> (+ -wal, -shm: SQLite can still open them
// together); returns the new name of the file.
std::filesystem::path move_aside(const std::filesystem::path& file);

}  // namespace nnm::store
