// open_store() (store.h): the backend --database names.
#include "cyclo/service/store.h"

#include "cyclo/service/pg.h"
#include "cyclo/service/pg_store.h"
#include "cyclo/service/sqlite_store.h"

namespace cyclo::service {

bool valid_database(const std::string& database, std::string* why) {
  if (database.empty()) return true;
  if (database.rfind("sqlite:", 0) == 0) {
    if (database.size() > 7) return true;
    return *why = "--database: 'sqlite:' needs a file after it (sqlite:/var/lib/cyclo/cyclo.db)", false;
  }
  if (pg::is_uri(database)) {
    std::string reason;
    if (pg::parse_uri(database, &reason)) return true;
    return *why = "--database: '" + pg::redact(database) + "' is not a valid PostgreSQL URI: " + reason, false;
  }
  return *why = "--database: expected sqlite:PATH or a PostgreSQL URI (postgresql://user:password@host:5432/db), given '" +
                pg::redact(database) + "'",
         false;
}

std::unique_ptr<Store> open_store(const std::string& database, const std::filesystem::path& data_dir) {
  std::string why;
  if (!valid_database(database, &why)) throw StoreError(why);
  if (database.empty()) return std::make_unique<SqliteStore>(data_dir);
  if (database.rfind("sqlite:", 0) == 0) return SqliteStore::open_file(database.substr(7));
  return std::make_unique<PgStore>(database);
}

}  // namespace cyclo::service
