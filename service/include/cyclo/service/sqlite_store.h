// The embedded store: one SQLite database (<data-dir>/cyclo.db by default, or --database sqlite:PATH), in WAL
// mode. The default backend, and what one service on one machine needs.
//
// Durability: synchronous=FULL. In WAL mode NORMAL already survives a killed process, but may lose the
// last commits on power loss; the service acknowledges a cam (201) only after its commit, so FULL makes
// "acknowledged" mean "on disk". A cam is a handful of fsyncs next to seconds of geometry, so the cost
// does not show.
//
// Cam files are BLOB columns of the cam's row. Jobs that were queued or running when the previous process
// died are marked failed with error code "interrupted" on open (one process owns the file).
//
// Quota: used_bytes() is the database's pages in use (page size x (pages - free pages)); the free pages, those
// of deleted rows, are used again first.
//
// Thread-safe: one connection behind a mutex (SQLite serialises writers anyway).
#pragma once

#include <filesystem>
#include <functional>
#include <mutex>

#include "cyclo/service/store.h"

struct sqlite3;

namespace cyclo::service {

class SqliteStore final : public Store {
 public:
  /// <data_dir>/cyclo.db; creates the directory if needed, opens (or creates) the database and migrates it.
  explicit SqliteStore(const std::filesystem::path& data_dir);
  /// The database file itself (its directory is created if needed).
  static std::unique_ptr<SqliteStore> open_file(const std::filesystem::path& file);
  ~SqliteStore() override;

  std::string backend() const override { return "sqlite"; }
  std::string location() const override { return path_; }
  int interrupted_jobs() const override { return interrupted_; }
  int schema_version() override;

  void set_quota(std::size_t bytes) override;
  /// Bytes of the database's pages in use (page size x (pages - free pages)).
  std::size_t used_bytes() override;

  void put_cam(const CamRecord& cam) override;
  std::optional<CamSummary> cam(const std::string& id) override;
  std::optional<std::string> cam_file(const std::string& id, CamFile which) override;
  std::vector<CamSummary> list_cams(int limit, const std::optional<std::string>& before) override;
  long long cam_count() override;
  bool set_cam_label(const std::string& id, const std::optional<std::string>& label,
                     const std::optional<std::string>& notes) override;
  void put_cams(const std::vector<CamRecord>& cams) override;
  void put_campaign_cams(const std::string& campaign_id, const std::vector<CamRecord>& cams,
                         const std::vector<CampaignCamRecord>& links) override;
  std::vector<CampaignCamRecord> campaign_cams(const std::string& campaign_id) override;
  CamDeletion delete_cam(const std::string& id, std::string* user = nullptr) override;

  void put_campaign(const CampaignRecord& campaign) override;
  bool set_campaign_controller(const std::string& id, const json& controller) override;
  bool set_campaign_mass_moment(const std::string& id, const json& mass_moment) override;
  std::optional<CampaignRecord> campaign(const std::string& id) override;
  std::vector<CampaignRecord> list_campaigns(int limit, const std::optional<std::string>& before) override;
  void put_run(const RunRecord& run) override;
  bool delete_run(const std::string& campaign_id, const std::string& run_id) override;
  std::vector<RunRecord> runs(const std::string& campaign_id, bool with_reduction = false) override;
  std::vector<RunRecord> runs_without_model() override;
  void set_run_model(const std::string& run_id, const json& model) override;

  void put_calibration(const CalibrationRecord& calibration) override;
  std::optional<CalibrationRecord> calibration(const std::string& name, bool with_request = false) override;
  std::vector<CalibrationRecord> list_calibrations(int limit, const std::optional<std::string>& before) override;

  void put_aerofoil(const AerofoilRecord& aerofoil) override;
  std::optional<AerofoilRecord> aerofoil(const std::string& name, bool with_request = false) override;
  std::vector<AerofoilRecord> list_aerofoils(int limit, const std::optional<std::string>& before) override;

  void put_job(const JobRecord& job) override;
  void update_job(const std::string& id, const std::string& state, double progress, const json& result,
                  const json& error) override;
  std::optional<JobRecord> job(const std::string& id) override;
  std::vector<std::pair<std::string, long long>> job_counts() override;

 private:
  struct FileTag {};
  SqliteStore(const std::filesystem::path& file, FileTag);
  void exec(const char* sql);
  void insert_cam(const CamRecord& cam);
  void transaction(const std::function<void()>& body);
  void migrate();
  std::size_t used_bytes_locked();
  /// Throws StoreFull when `incoming` more bytes would pass the quota. The caller holds the lock.
  void check_quota(std::size_t incoming);
  std::string path_;
  sqlite3* db_ = nullptr;
  std::mutex mu_;
  int interrupted_ = 0;
  std::size_t quota_ = 0;
};

}  // namespace cyclo::service
