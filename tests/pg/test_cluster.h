// The tests' PostgreSQL cluster (tests/pg/cluster.sh via the ctest fixture pg_cluster): its URI, and a fresh
// database per test so that tests run in parallel on the one cluster.
//
//   const std::string uri = cyclo::test::pg::fresh_database("store");   // postgresql://.../store_<unique>
//
// A test registered with cyclo_test(... PG ...) has CYCLO_TEST_PG_URI_FILE set; run alone (no fixture), the
// helpers throw with what to do instead.
#pragma once

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>

#include "cyclo/service/pg.h"

namespace cyclo::test::pg {

/// True when the cluster's URI file is named and present.
inline bool cluster_available() {
  const char* file = std::getenv("CYCLO_TEST_PG_URI_FILE");
  return file && std::ifstream(file).good();
}

/// The cluster's URI (its `postgres` database).
inline std::string cluster_uri() {
  const char* file = std::getenv("CYCLO_TEST_PG_URI_FILE");
  if (!file) {
    throw std::runtime_error(
        "CYCLO_TEST_PG_URI_FILE is not set: run the test through ctest (fixture pg_cluster), or start "
        "tests/pg/cluster.sh start DIR and set CYCLO_TEST_PG_URI_FILE=DIR/uri");
  }
  std::ifstream in(file);
  std::string uri;
  if (!std::getline(in, uri) || uri.empty()) throw std::runtime_error(std::string("no URI in ") + file + " (did pg.cluster.start run?)");
  return uri;
}

/// The URI of database `name` on the cluster.
inline std::string database_uri(const std::string& name) {
  const std::string base = cluster_uri();
  return base.substr(0, base.rfind('/') + 1) + name;
}

/// Creates an empty database with a name no other test uses (prefix, process id, counter, random) and
/// returns its URI.
inline std::string fresh_database(const std::string& prefix) {
  static std::atomic<int> counter{0};
  static const unsigned salt = std::random_device{}();
  const std::string name = prefix + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + "_" +
                           std::to_string(salt % 100000);
  service::pg::Connection admin(cluster_uri());
  admin.exec_script("CREATE DATABASE \"" + name + "\"");
  return database_uri(name);
}

}  // namespace cyclo::test::pg
