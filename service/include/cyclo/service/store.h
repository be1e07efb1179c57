// The store: cams, jobs, campaigns and their runs, calibrations and aerofoils. One interface (Store), two
// backends with the same schema versions, migrations and semantics:
//   SqliteStore (sqlite_store.h)   the embedded default, one SQLite file (<data-dir>/cyclo.db or sqlite:PATH)
//   PgStore     (pg_store.h)       a PostgreSQL database (postgresql://...), which several replicas share
// open_store() picks one from --database / CYCLO_DATABASE.
//
// Atomicity: a campaign, a run (with its reduction) and a set of perturbation cams are each one
// transaction. A cam (request, manifest, STL, 3MF, DXF, SVGs) is one row written in one transaction, so a
// process killed at any moment leaves the cam either whole or absent. Both backends keep a cam's files in its
// row (SQLite BLOB, PostgreSQL bytea).
//
// Schema: table schema_version holds the version; opening applies the missing migrations in order, each in
// its own transaction. Version 1: cams, jobs. Version 2 adds campaigns and their runs (runs.campaign_id
// references campaigns; foreign keys are on). Version 3 adds stored calibrations (transfer-function
// tables, unique by name, never changed once stored) and a campaign's default calibration
// (campaigns.calibration references calibrations.name). Version 4 stores with each run what the model predicted
// at its inputs (runs.model), so that reading a campaign never runs the model; rows stored before version 4
// have it null until the service fills them in once (runs_without_model, set_run_model). Version 5 lists the
// cams ordered from a campaign, in order, with their kind and inputs (campaign_cams). Version 6 adds a
// campaign's controller (campaigns.controller, JSON; null for the batch identification). Version 7 stores each
// cam's 3MF package (cams.threemf, NULL for a draft without a mesh and for cams stored before it). Version 8
// adds stored aerofoils (tables unique by name, never changed once stored). Version 9 adds a cam's label and
// notes. Version 10 adds job chunks with their leases (job_chunks; jobs.chunk_count, owner, replicas) for the
// queue several replicas share on PostgreSQL (pg_queue.h).
//
// Quota (set_quota): a write that would take the store's used_bytes() past the quota throws StoreFull and
// changes nothing; what used_bytes() measures is each backend's (its header). Small bookkeeping writes (job
// states, errors) are not counted, so a job can always be recorded as failed.
//
// A name already taken (calibrations, aerofoils) throws StoreConflict; any other refusal (a foreign key, a check,
// an id already stored) a StoreError (PostgreSQL: StoreConflict, a StoreError, for the id too); nothing is
// written either way.
//
// All methods are thread-safe.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cyclo/api/problem.h"

namespace cyclo::service {

using api::json;

struct CamRecord {
  std::string id;
  std::string created_at;
  json request;
  json manifest;
  std::string stl, dxf, svg, departure_svg;
  std::string threemf;  ///< the 3MF package; empty: none (a draft without a mesh), stored as NULL
  std::string label;    ///< the researcher's label and notes (schema 9); empty: none, stored as NULL
  std::string notes;
};

struct CamSummary {
  std::string id;
  std::string created_at;
  json manifest;
  bool has_threemf = false;  ///< a 3MF is stored (none for a draft without a mesh, or a cam stored before version 6)
  std::string label;         ///< empty: none (every cam stored before version 9)
  std::string notes;
};

enum class CamFile { kStl, kDxf, kSvg, kDepartureSvg, kThreeMf };

struct JobRecord {
  std::string id;
  std::string kind;     ///< "sweep"
  std::string state;    ///< queued, running, succeeded, failed, cancelled
  double progress = 0;  ///< 0..1
  std::string created_at, updated_at;
  json request;
  json result;  ///< null unless succeeded
  json error;   ///< null unless failed: {code, message}
  json replicas;  ///< a chunked job's share per replica [{replica, chunks, points}] (schema 10); null: one process
};

/// A stored campaign: the case (a performance request without hhc) and the identified harmonics.
struct CampaignRecord {
  std::string id;
  std::string created_at;
  std::string name;
  json request;    ///< {operating_point, rotor, air, model} as given
  json harmonics;  ///< [3]
  long long run_count = 0;
  std::optional<std::string> calibration;  ///< the stored calibration its runs' reductions use by default
  json controller;  ///< closed-loop settings (api/campaign_controller.h), or null: the batch identification
  /// The blade mass moment m x_g its last identification fitted (schema 11): api::identify_mass_moment's answer
  /// without the per-run model z, with "runs" the ids of the runs it used and "identified_at"; or
  /// {"status": "undetermined", "reason", "runs", "identified_at"}; null: never identified.
  json mass_moment;
};

/// A stored calibration: the rig's transfer functions as tables, under a unique name.
struct CalibrationRecord {
  std::string id;
  std::string name;
  std::string created_at;
  std::string description;
  json request;  ///< as posted (tables or shaker records); not returned by the listing
  json axes;     ///< {fx?, fy?, mz?: {source, min_hz, max_hz, near_resonance_hz, points}}
};

/// A stored aerofoil: its tables (as an AeroDyn file) under a unique name, never changed.
struct AerofoilRecord {
  std::string id;
  std::string name;
  std::string created_at;
  std::string description;
  json request;         ///< as posted; not returned by the listing
  std::string aerodyn;  ///< the tables, written as an AeroDyn file (reads back to the same doubles)
  json summary;         ///< per table: Reynolds number, rows, alpha_0, lift slope, C_L max/min, C_D min
};

/// One measured run of a campaign.
struct RunRecord {
  std::string id;
  std::string campaign_id;
  std::string created_at;
  std::string kind;  ///< baseline, perturbation, optimum, other
  json hhc;          ///< resolved inputs (degrees, sine/cosine and amplitude/phase)
  std::optional<std::string> cam_id;
  json vibration;    ///< the measured {z, labels, j, v, source}
  json reduction;    ///< the reduction response, or null
  bool reduced = false;
  json model;        ///< the model's vibration at the run's inputs, stored with it (null: not yet computed)
};

/// A cam ordered from a campaign, in the campaign's order: what it is for and with which inputs.
struct CampaignCamRecord {
  long long position = 0;  ///< 0, 1, ... in the order the cams were ordered
  std::string cam_id;
  std::string kind;        ///< perturbation, confirmation, single_step
  json detail;             ///< {hhc, component?, amplitude_deg?, phase_deg?}
  std::string created_at;
  bool stored = true;      ///< false once the cam itself was deleted (the entry stays)
  bool has_threemf = false;  ///< the stored cam has a 3MF
};

class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A write refused by a uniqueness constraint (a calibration name already taken).
class StoreConflict : public StoreError {
 public:
  using StoreError::StoreError;
};

/// A write refused because the store would exceed its quota (or the disk is full).
class StoreFull : public api::OperationError {
 public:
  explicit StoreFull(const std::string& detail) : api::OperationError(api::Refusal::kStoreFull, "store_full", detail) {}
};

/// A call refused because the database cannot be reached now (PostgreSQL down or restarting, the network
/// between): temporary, nothing was written; 503 store_unavailable with a Retry-After.
class StoreUnavailable : public api::OperationError {
 public:
  explicit StoreUnavailable(const std::string& detail)
      : api::OperationError(api::Refusal::kUnavailable, "store_unavailable", detail) {
    retry_after_s = 5;
  }
};

/// What delete_cam did.
enum class CamDeletion { kDeleted, kNotFound, kInUse };

class Store {
 public:
  static constexpr int kSchemaVersion = 11;

  Store() = default;
  virtual ~Store() = default;
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  /// "sqlite" or "postgresql".
  virtual std::string backend() const = 0;
  /// Where the store is, fit to print: the SQLite file, or the PostgreSQL URI with its password as "***".
  virtual std::string location() const = 0;
  /// How many jobs opening found interrupted (queued or running when the last process stopped). SQLite
  /// marks them failed ("interrupted"); PostgreSQL, which several replicas share, leaves other replicas'
  /// jobs alone (0: the job queue's leases decide which jobs are dead).
  virtual int interrupted_jobs() const = 0;
  virtual int schema_version() = 0;

  /// The most used_bytes() may reach; 0: no quota.
  virtual void set_quota(std::size_t bytes) = 0;
  /// What the quota measures (each backend's header says what that is).
  virtual std::size_t used_bytes() = 0;

  virtual void put_cam(const CamRecord& cam) = 0;
  virtual std::optional<CamSummary> cam(const std::string& id) = 0;
  /// The file's bytes; nullopt when there is no such cam, or (kThreeMf) when the cam has no 3MF.
  virtual std::optional<std::string> cam_file(const std::string& id, CamFile which) = 0;
  /// Newest first; `before` (an id) continues a listing after its last item.
  virtual std::vector<CamSummary> list_cams(int limit, const std::optional<std::string>& before) = 0;
  virtual long long cam_count() = 0;
  /// Sets a stored cam's label and/or notes (nullopt: unchanged; "": cleared); nothing else of the cam changes.
  /// False when there is no such cam.
  virtual bool set_cam_label(const std::string& id, const std::optional<std::string>& label,
                             const std::optional<std::string>& notes) = 0;

  /// Several cams in one transaction: all stored or none.
  virtual void put_cams(const std::vector<CamRecord>& cams) = 0;
  /// Cams ordered from a campaign and their entries in its list, all in one transaction (the entries are
  /// appended after the campaign's earlier ones, positions numbered on).
  virtual void put_campaign_cams(const std::string& campaign_id, const std::vector<CamRecord>& cams,
                                 const std::vector<CampaignCamRecord>& links) = 0;
  /// The campaign's cams in the order they were ordered.
  virtual std::vector<CampaignCamRecord> campaign_cams(const std::string& campaign_id) = 0;
  /// Removes a cam unless a campaign run names it (kInUse, with that run's "campaign/run" in *user).
  virtual CamDeletion delete_cam(const std::string& id, std::string* user = nullptr) = 0;

  virtual void put_campaign(const CampaignRecord& campaign) = 0;
  /// Sets a campaign's controller settings (null: back to the batch identification); false when no such campaign.
  virtual bool set_campaign_controller(const std::string& id, const json& controller) = 0;
  /// Sets a campaign's identified mass moment (CampaignRecord::mass_moment; null clears it); false when no such
  /// campaign.
  virtual bool set_campaign_mass_moment(const std::string& id, const json& mass_moment) = 0;
  virtual std::optional<CampaignRecord> campaign(const std::string& id) = 0;
  /// Newest first, like list_cams.
  virtual std::vector<CampaignRecord> list_campaigns(int limit, const std::optional<std::string>& before) = 0;
  /// One run in one transaction (the campaign must exist).
  virtual void put_run(const RunRecord& run) = 0;
  /// Removes a run posted by mistake; false when the campaign has no such run.
  virtual bool delete_run(const std::string& campaign_id, const std::string& run_id) = 0;
  /// A campaign's runs, oldest first; the reduction documents only when asked for.
  virtual std::vector<RunRecord> runs(const std::string& campaign_id, bool with_reduction = false) = 0;
  /// Runs stored without the model's prediction (before schema 4): id, campaign id and hhc filled in.
  virtual std::vector<RunRecord> runs_without_model() = 0;
  virtual void set_run_model(const std::string& run_id, const json& model) = 0;

  /// Throws StoreConflict when the name is taken.
  virtual void put_calibration(const CalibrationRecord& calibration) = 0;
  /// By name; the posted request only when asked for.
  virtual std::optional<CalibrationRecord> calibration(const std::string& name, bool with_request = false) = 0;
  /// Newest first, without the requests.
  virtual std::vector<CalibrationRecord> list_calibrations(int limit, const std::optional<std::string>& before) = 0;

  /// Throws StoreConflict when the name is taken.
  virtual void put_aerofoil(const AerofoilRecord& aerofoil) = 0;
  /// By name, with its AeroDyn text; the posted request only when asked for.
  virtual std::optional<AerofoilRecord> aerofoil(const std::string& name, bool with_request = false) = 0;
  /// Newest first, without the requests or the tables' text.
  virtual std::vector<AerofoilRecord> list_aerofoils(int limit, const std::optional<std::string>& before) = 0;

  virtual void put_job(const JobRecord& job) = 0;
  virtual void update_job(const std::string& id, const std::string& state, double progress, const json& result,
                          const json& error) = 0;
  virtual std::optional<JobRecord> job(const std::string& id) = 0;
  virtual std::vector<std::pair<std::string, long long>> job_counts() = 0;
};

/// The store --database names: "" (or unset) for SQLite at <data_dir>/cyclo.db, "sqlite:PATH" for SQLite at
/// PATH, "postgresql://..." or "postgres://..." for PostgreSQL. Opens, creates and migrates; throws StoreError
/// (a bad value, an unreachable server: the message never holds the password).
std::unique_ptr<Store> open_store(const std::string& database, const std::filesystem::path& data_dir);

/// Checks a --database value without opening anything; false with the reason (the password cut out).
bool valid_database(const std::string& database, std::string* why);

}  // namespace cyclo::service
