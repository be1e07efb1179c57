// The libpq layer (cyclo/service/pg.h) against the tests' PostgreSQL cluster: parameters and results,
// bytea byte for byte, SQLSTATEs, transactions, advisory locks, and passwords kept out of messages.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <random>
#include <thread>

#include "cyclo/service/pg.h"
#include "test_cluster.h"

namespace cyclo::service::pg {
namespace {

class PgTest : public ::testing::Test {
 protected:
  void SetUp() override { uri_ = test::pg::fresh_database("pgtest"); }
  std::string uri_;
};

TEST_F(PgTest, TextNumbersAndNullsRoundTrip) {
  Connection db(uri_);
  db.exec_script("CREATE TABLE t (i BIGINT, d DOUBLE PRECISION, s TEXT, b BOOLEAN)");
  const long long big = std::numeric_limits<long long>::min();
  const double tenth = 0.1, tiny = 4.9406564584124654e-324, huge = 1.7976931348623157e308;
  const std::string unicode = "r\xC3\xB6tor \xE2\x80\x94 'quoted' \"and\" \\backslash";
  db.exec("INSERT INTO t VALUES ($1, $2, $3, $4)", {big, tenth, unicode, true});
  db.exec("INSERT INTO t VALUES ($1, $2, $3, $4)", {42, tiny, std::nullopt, false});
  db.exec("INSERT INTO t VALUES ($1, $2, $3, $4)", {Param(), huge, "", Param()});
  db.exec("INSERT INTO t VALUES ($1, $2, NULL, NULL)", {0, std::numeric_limits<double>::infinity()});
  db.exec("INSERT INTO t VALUES ($1, $2, NULL, NULL)", {1, std::nan("")});
  Result r = db.exec("SELECT i, d, s, b FROM t ORDER BY i NULLS LAST");
  ASSERT_EQ(r.rows(), 5);
  ASSERT_EQ(r.columns(), 4);
  EXPECT_EQ(r.int64(0, 0), big);
  EXPECT_EQ(r.float64(0, 1), tenth);  // exact: the shortest round-trip text reads back to the same double
  EXPECT_EQ(r.text(0, 2), unicode);
  EXPECT_TRUE(r.boolean(0, 3));
  EXPECT_EQ(r.int64(1, 0), 0);
  EXPECT_TRUE(std::isinf(r.float64(1, 1)));
  EXPECT_EQ(r.int64(2, 0), 1);
  EXPECT_TRUE(std::isnan(r.float64(2, 1)));
  EXPECT_EQ(r.int64(3, 0), 42);
  EXPECT_EQ(r.float64(3, 1), tiny);
  EXPECT_TRUE(r.is_null(3, 2));
  EXPECT_FALSE(r.boolean(3, 3));
  EXPECT_TRUE(r.is_null(4, 0));
  EXPECT_EQ(r.float64(4, 1), huge);
  EXPECT_FALSE(r.is_null(4, 2));  // an empty text is not NULL
  EXPECT_EQ(r.text(4, 2), "");
  EXPECT_TRUE(r.is_null(4, 3));
  EXPECT_EQ(r.column("d"), 1);
  EXPECT_EQ(r.column("nope"), -1);
  EXPECT_THROW(r.text(5, 0), Error);
  EXPECT_THROW(r.int64(0, 2), Error);  // text, not an integer
  EXPECT_EQ(db.exec("UPDATE t SET s = 'x' WHERE i IS NOT NULL").affected(), 4);
  // A NUL in a text parameter: refused, not cut at the NUL (libpq reads text parameters as C strings).
  try {
    db.exec("INSERT INTO t (s) VALUES ($1)", {std::string("ab\0cd", 5)});
    FAIL() << "stored";
  } catch (const Error& e) {
    EXPECT_EQ(e.sqlstate(), "22021") << e.what();
  }
  EXPECT_EQ(db.exec("SELECT count(*) FROM t WHERE s = 'ab'").int64(0, 0), 0);
}

TEST_F(PgTest, ByteaRoundTripsByteForByte) {
  Connection db(uri_);
  db.exec_script("CREATE TABLE f (id INT PRIMARY KEY, data BYTEA)");
  std::string every;  // each byte value, NUL included, twice
  for (int k = 0; k < 512; ++k) every.push_back(static_cast<char>(k & 0xff));
  std::mt19937 gen(16);
  std::string large(3 << 20, '\0');  // a cam-sized file
  for (char& c : large) c = static_cast<char>(gen() & 0xff);
  db.exec("INSERT INTO f VALUES (1, $1)", {Param::binary(every)});
  db.exec("INSERT INTO f VALUES (2, $1)", {Param::binary(large)});
  db.exec("INSERT INTO f VALUES (3, $1)", {Param::binary("")});
  db.exec("INSERT INTO f VALUES (4, $1)", {Param::binary_or_null("")});
  Result r = db.exec("SELECT id, data, octet_length(data) FROM f ORDER BY id");
  ASSERT_EQ(r.rows(), 4);
  EXPECT_EQ(r.bytes(0, 1), every);
  EXPECT_EQ(r.int64(0, 2), 512);
  EXPECT_TRUE(r.bytes(1, 1) == large) << "3 MiB of random bytes differ after the round trip";
  EXPECT_EQ(r.int64(1, 2), 3 << 20);
  EXPECT_FALSE(r.is_null(2, 1));
  EXPECT_EQ(r.bytes(2, 1), "");
  EXPECT_TRUE(r.is_null(3, 1));
  // Binary results: the same bytes, as they came.
  Result b = db.exec_binary("SELECT data FROM f WHERE id = $1", {2});
  EXPECT_TRUE(b.bytes(0, 0) == large);
  EXPECT_EQ(db.exec_binary("SELECT data FROM f WHERE id = 1").bytes(0, 0), every);
  EXPECT_TRUE(db.exec_binary("SELECT data FROM f WHERE id = 4").is_null(0, 0));
}

TEST_F(PgTest, ErrorsCarryTheSqlstate) {
  Connection db(uri_);
  db.exec_script("CREATE TABLE u (name TEXT UNIQUE)");
  db.exec("INSERT INTO u VALUES ($1)", {"a"});
  try {
    db.exec("INSERT INTO u VALUES ($1)", {"a"});
    FAIL() << "a duplicate was stored";
  } catch (const Error& e) {
    EXPECT_EQ(e.sqlstate(), "23505");
    EXPECT_TRUE(e.unique_violation());
    EXPECT_FALSE(e.retryable());
    EXPECT_NE(std::string(e.what()).find("duplicate key"), std::string::npos) << e.what();
  }
  try {
    db.exec("SELEC 1");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.sqlstate(), "42601") << e.what();  // syntax_error
  }
  // The connection is usable after an error outside a transaction.
  EXPECT_EQ(db.exec("SELECT count(*) FROM u").int64(0, 0), 1);
}

TEST_F(PgTest, TransactionRollsBackUnlessCommitted) {
  Connection db(uri_);
  db.exec_script("CREATE TABLE t (v INT)");
  {
    Transaction tx(db);
    db.exec("INSERT INTO t VALUES (1)");
  }  // no commit: rolled back
  {
    Transaction tx(db);
    db.exec("INSERT INTO t VALUES (2)");
    tx.commit();
  }
  try {
    Transaction tx(db);
    db.exec("INSERT INTO t VALUES (3)");
    db.exec("INSERT INTO t VALUES ('not a number')");
    tx.commit();
  } catch (const Error& e) {
    EXPECT_EQ(e.sqlstate(), "22P02") << e.what();
  }
  Result r = db.exec("SELECT v FROM t ORDER BY v");
  ASSERT_EQ(r.rows(), 1);
  EXPECT_EQ(r.int64(0, 0), 2);
}

TEST_F(PgTest, SerialisationFailureIsRetryable) {
  // Write skew under SERIALIZABLE: each transaction reads what the other writes; the second to commit fails.
  Connection a(uri_), b(uri_);
  a.exec_script("CREATE TABLE s (class INT, v INT); INSERT INTO s VALUES (1, 10), (2, 20)");
  Transaction ta(a, "BEGIN ISOLATION LEVEL SERIALIZABLE");
  Transaction tb(b, "BEGIN ISOLATION LEVEL SERIALIZABLE");
  a.exec("SELECT sum(v) FROM s WHERE class = 1");
  b.exec("SELECT sum(v) FROM s WHERE class = 2");
  a.exec("INSERT INTO s VALUES (2, 1)");
  b.exec("INSERT INTO s VALUES (1, 1)");
  ta.commit();
  try {
    tb.commit();
    FAIL() << "both serialisable transactions committed";
  } catch (const Error& e) {
    EXPECT_EQ(e.sqlstate(), "40001") << e.what();
    EXPECT_TRUE(e.retryable());
  }
}

TEST_F(PgTest, AdvisoryLockExcludesOtherSessions) {
  Connection a(uri_), b(uri_);
  constexpr long long kKey = 0x6379636c6f;
  {
    AdvisoryLock held(a, kKey);
    EXPECT_FALSE(try_advisory_lock(b, kKey));
    std::atomic<bool> released{false}, b_saw_released{false};
    std::thread waiter([&] {
      Connection c(uri_);
      AdvisoryLock wait(c, kKey);  // blocks until `held` goes
      b_saw_released = released.load();
    });
    // Give the waiter no timing to rely on: it can only take the lock after this flag is set and the lock freed.
    released = true;
    advisory_unlock(a, kKey);
    waiter.join();
    EXPECT_TRUE(b_saw_released);
    advisory_lock(a, kKey);  // `held` unlocks again on leaving the scope
  }
  EXPECT_TRUE(try_advisory_lock(b, kKey));
  advisory_unlock(b, kKey);
  // The transaction-level lock ends with its transaction.
  {
    Transaction tx(a);
    advisory_xact_lock(a, kKey);
    EXPECT_FALSE(try_advisory_lock(b, kKey));
    tx.commit();
  }
  EXPECT_TRUE(try_advisory_lock(b, kKey));
}

TEST(PgUri, PasswordsNeverReachMessages) {
  const std::string secret = "s3cret-Pw_9";
  // Port 1: nothing listens there, so the connection fails and its message is what is checked.
  std::string uri = "postgresql://cyclo:" + secret + "@127.0.0.1:1/cyclo?connect_timeout=5";
  try {
    Connection c(uri);
    FAIL() << "connected to port 1";
  } catch (const Error& e) {
    EXPECT_EQ(e.sqlstate(), "08001");
    EXPECT_EQ(std::string(e.what()).find(secret), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("postgresql://cyclo:***@127.0.0.1:1/cyclo"), std::string::npos) << e.what();
  }
  EXPECT_EQ(redact(uri), "postgresql://cyclo:***@127.0.0.1:1/cyclo?connect_timeout=5");
  EXPECT_EQ(redact("postgres://u@h/db"), "postgres://u@h/db");
  EXPECT_EQ(redact("postgres://h/db?user=u&password=" + secret + "&sslmode=disable"),
            "postgres://h/db?user=u&password=***&sslmode=disable");
  EXPECT_EQ(redact("postgresql://u:p%40ss@h:5/db"), "postgresql://u:***@h:5/db");
  EXPECT_TRUE(is_uri("postgresql://h/db"));
  EXPECT_TRUE(is_uri("postgres://h/db"));
  EXPECT_FALSE(is_uri("sqlite:/tmp/x.db"));
  std::string why;
  EXPECT_TRUE(parse_uri("postgresql://u:pw@h:5432/db", &why)) << why;
  EXPECT_FALSE(parse_uri("postgresql://u:" + secret + "@h:5432/db?bogus_option=1", &why));
  EXPECT_NE(why.find("bogus_option"), std::string::npos) << why;
  EXPECT_EQ(why.find(secret), std::string::npos) << why;
}

TEST(PgUri, ClusterHelperGivesSeparateDatabases) {
  const std::string one = test::pg::fresh_database("pgsep"), two = test::pg::fresh_database("pgsep");
  EXPECT_NE(one, two);
  Connection a(one), b(two);
  a.exec_script("CREATE TABLE only_here (v INT)");
  EXPECT_EQ(b.exec("SELECT count(*) FROM pg_tables WHERE tablename = 'only_here'").int64(0, 0), 0);
  EXPECT_EQ(a.exec("SELECT current_database()").text(0, 0), one.substr(one.rfind('/') + 1));
}

}  // namespace
}  // namespace cyclo::service::pg
