#include "server/store/store_check.hpp"

#include <algorithm>
#include <ctime>

#include "server/store/sqlite_db.hpp"

namespace nnm::store {
namespace {

std::int64_t single_int(const Database& db, const std::string& sql) {
  Statement query(db, sql);
  if (!query.step()) throw SqliteError("'" + sql + "' gave no row");
  return query.column_int(0);
}

// "ok", or the first problem PRAGMA quick_check reports and how many more there are.
std::string quick_check(const Database& db) {
  Statement query(db, "PRAGMA quick_check");
  std::string first;
  int problems = 0;
  while (query.step()) {
    if (problems++ == 0) first = query.column_text(0);
  }
  if (problems > 1) first += " (and " + std::to_string(problems - 1) + " more problems)";
  return first;
}

// The schema, the tables and the id sequence of a file that passed quick_check.
StoreInspection inspect_contents(const Database& db, std::int64_t version) {
  const std::int64_t tables =
      single_int(db, "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name IN ('requests', 'jobs', 'results')");
  if (tables == 0 && version == 0) return {};
  if (tables != 3 || version < 0)
    return {"schema version " + std::to_string(version) + " with " + std::to_string(tables) + " of its 3 tables", 0};
  const std::int64_t largest = single_int(db, "SELECT coalesce(max(id), 0) FROM jobs");
  const std::int64_t sequence = single_int(db, "SELECT coalesce(max(seq), 0) FROM sqlite_sequence WHERE name = 'jobs'");
  if (sequence < largest)
    return {"its job id sequence (" + std::to_string(sequence) + ") is behind its largest job id (" + std::to_string(largest) + ")", 0};
  return {std::nullopt, largest};
}

std::string utc_stamp() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y%m%dT%H%M%SZ", &utc);
  return text;
}

}  // namespace

StoreInspection inspect_store(const std::filesystem::path& file) {
  std::int64_t version = 0;
  StoreInspection found;
  try {
    const Database db(file);
    if (const std::string check = quick_check(db); check != "ok") return {"PRAGMA quick_check: " + check, 0};
    version = single_int(db, "PRAGMA user_version");
    if (version <= kSchemaVersion) found = inspect_contents(db, version);
  } catch (const SqliteError& e) {
    return {e.what(), 0};
  }
  if (version > kSchemaVersion)
    throw StoreError("'" + file.string() + "' has schema version " + std::to_string(version) + " but this nnm knows only up to " +
                     std::to_string(kSchemaVersion) + " (a newer nnm's store?); not starting");
  return found;
}

std::optional<std::int64_t> salvage_last_job_id(const std::filesystem::path& file) {
  std::optional<std::int64_t> largest;
  for (const char* sql : {"SELECT max(seq) FROM sqlite_sequence WHERE name = 'jobs'", "SELECT max(id) FROM jobs"}) {
    try {
      const Database db(file);
      Statement query(db, sql);
      if (query.step() && !query.column_is_null(0)) largest = std::max(largest.value_or(0), query.column_int(0));
    } catch (const SqliteError&) {
      // This part of the file is unreadable: the other query may still answer.
    }
  }
  return largest;
}

std::filesystem::path move_aside(const std::filesystem::path& file) {
  const std::string stem = file.string() + ".damaged-" + utc_stamp();
  std::string aside = stem;
  for (int n = 2; std::filesystem::exists(aside); ++n) aside = stem + "-" + std::to_string(n);
  for (const char* suffix : {"", "-wal", "-shm"})
    if (std::filesystem::exists(file.string() + suffix)) std::filesystem::rename(file.string() + suffix, aside + suffix);
  return aside;
}

}  // namespace nnm::store
