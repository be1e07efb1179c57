// The model registry: aerodynamics, inflow and load-contribution models by name (ModelOptions selects).
//
// A model is one file and one registration. A built-in model's file defines the model and a function
// `void register_NAME(ModelRegistry&)`; the one line CYCLO_BUILTIN_MODEL(register_NAME) in
// rotor/src/builtin_models.h registers it (the registry calls each of those functions explicitly the
// first time it is used, so the linker cannot drop a model from the static library). Code outside the
// library registers at run time with the same calls on model_registry():
//
//   template <typename T>
//   class ConstantLift final : public BladeAerodynamics<T> {          // a model for every scalar
//    public:
//     explicit ConstantLift(const ModelContext&) {}
//     void evaluate(const BladeFlow<T>& f, bool, SectionCoefficients<T>* out) const override {
//       out->cl.assign(f.samples, T(0.5));
//       out->cd.assign(f.samples, T(0.0));
//     }
//   };
//   model_registry().add_blade_aerodynamics<ConstantLift>("constant_lift", "C_L = 0.5, no drag");
//   c.model.aerodynamics = "constant_lift";                            // then RotorModel(c) uses it
//
// Scalars. add_X<Model>() takes a class template and builds Model<T> for double and every Jet
// (ScalarSupport::kDoubleAndJets); add_X_double<Model>() takes a class deriving from X<double> and
// registers a double-only model: RotorModel evaluates with it, and asking it for a Jet (exact HHC
// derivatives) throws UnsupportedScalarError (scalars.h), which the HHC layer tests for.
//
// Thread safety: registration and look-up lock the registry; a RotorModel looks its models up once,
// at construction. Names are unique: registering a taken name throws std::invalid_argument.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "cyclo/rotor/aerodynamics.h"
#include "cyclo/rotor/inflow.h"
#include "cyclo/rotor/loads.h"
#include "cyclo/rotor/scalars.h"

namespace cyclo::rotor {

template <typename T>
using BladeAerodynamicsFactory = std::function<std::unique_ptr<BladeAerodynamics<T>>(const ModelContext&)>;
template <typename T>
using RotorAerodynamicsFactory = std::function<std::unique_ptr<RotorAerodynamics<T>>(const ModelContext&)>;
template <typename T>
using InflowModelFactory = std::function<std::unique_ptr<InflowModel<T>>(const ModelContext&)>;
template <typename T>
using LoadContributionFactory = std::function<std::unique_ptr<LoadContribution<T>>(const ModelContext&)>;

struct ModelEntry {
  std::string name;
  std::string description;
  ScalarSupport scalars = ScalarSupport::kDoubleAndJets;
};

/// An aerodynamics model: per blade (run through BladeElementRotor) or coupled (per rotor).
struct AerodynamicsEntry : ModelEntry {
  bool coupled = false;
  /// The model carries the induced flow itself (a free wake): RotorModel then requires the inflow
  /// model "none", so the induced velocity is not counted twice.
  bool owns_inflow = false;
  /// Every blade has its own history (a marched wake is not exactly periodic, so blade q is not
  /// blade 1 shifted): RotorModel then computes every blade grid (no shifted grids, revolution.h).
  bool every_blade = false;
  PerScalar<BladeAerodynamicsFactory> blade;  ///< when !coupled; empty functions for unsupported scalars
  PerScalar<RotorAerodynamicsFactory> rotor;  ///< when coupled
};

struct InflowEntry : ModelEntry {
  PerScalar<InflowModelFactory> make;
};

struct LoadEntry : ModelEntry {
  PerScalar<LoadContributionFactory> make;
};

/// Calls f(std::type_identity<T>{}) for every scalar type (scalars.h).
template <class F>
void for_each_model_scalar(F&& f) {
  f(std::type_identity<double>{});
  f(std::type_identity<Jet<2>>{});
  f(std::type_identity<Jet<4>>{});
  f(std::type_identity<Jet<8>>{});
  f(std::type_identity<Jet<16>>{});
  f(std::type_identity<Jet<34>>{});
}

/// Traits of a coupled aerodynamics model (AerodynamicsEntry::owns_inflow, every_blade). At namespace
/// scope: a nested class with default member initialisers cannot be a default argument inside its class.
struct CoupledTraits {
  bool owns_inflow = false;
  bool every_blade = false;
};

class ModelRegistry {
 public:
  void add(AerodynamicsEntry e);
  void add(InflowEntry e);
  void add(LoadEntry e);

  template <template <typename> class Model>
  void add_blade_aerodynamics(std::string name, std::string description) {
    AerodynamicsEntry e = entry<AerodynamicsEntry>(std::move(name), std::move(description), ScalarSupport::kDoubleAndJets);
    for_each_model_scalar([&]<typename T>(std::type_identity<T>) {
      e.blade.template get<T>() = [](const ModelContext& c) { return std::unique_ptr<BladeAerodynamics<T>>(new Model<T>(c)); };
    });
    add(std::move(e));
  }
  template <class Model>
  void add_blade_aerodynamics_double(std::string name, std::string description) {
    AerodynamicsEntry e = entry<AerodynamicsEntry>(std::move(name), std::move(description), ScalarSupport::kDoubleOnly);
    e.blade.template get<double>() = [](const ModelContext& c) { return std::unique_ptr<BladeAerodynamics<double>>(new Model(c)); };
    add(std::move(e));
  }
  template <template <typename> class Model>
  void add_rotor_aerodynamics(std::string name, std::string description) {
    AerodynamicsEntry e = entry<AerodynamicsEntry>(std::move(name), std::move(description), ScalarSupport::kDoubleAndJets);
    e.coupled = true;
    for_each_model_scalar([&]<typename T>(std::type_identity<T>) {
      e.rotor.template get<T>() = [](const ModelContext& c) { return std::unique_ptr<RotorAerodynamics<T>>(new Model<T>(c)); };
    });
    add(std::move(e));
  }
  template <class Model>
  void add_rotor_aerodynamics_double(std::string name, std::string description, CoupledTraits traits = {}) {
    AerodynamicsEntry e = entry<AerodynamicsEntry>(std::move(name), std::move(description), ScalarSupport::kDoubleOnly);
    e.coupled = true;
    e.owns_inflow = traits.owns_inflow;
    e.every_blade = traits.every_blade;
    e.rotor.template get<double>() = [](const ModelContext& c) { return std::unique_ptr<RotorAerodynamics<double>>(new Model(c)); };
    add(std::move(e));
  }
  template <template <typename> class Model>
  void add_inflow(std::string name, std::string description) {
    InflowEntry e = entry<InflowEntry>(std::move(name), std::move(description), ScalarSupport::kDoubleAndJets);
    for_each_model_scalar([&]<typename T>(std::type_identity<T>) {
      e.make.template get<T>() = [](const ModelContext& c) { return std::unique_ptr<InflowModel<T>>(new Model<T>(c)); };
    });
    add(std::move(e));
  }
  template <class Model>
  void add_inflow_double(std::string name, std::string description) {
    InflowEntry e = entry<InflowEntry>(std::move(name), std::move(description), ScalarSupport::kDoubleOnly);
    e.make.template get<double>() = [](const ModelContext& c) { return std::unique_ptr<InflowModel<double>>(new Model(c)); };
    add(std::move(e));
  }
  template <template <typename> class Model>
  void add_load_contribution(std::string name, std::string description) {
    LoadEntry e = entry<LoadEntry>(std::move(name), std::move(description), ScalarSupport::kDoubleAndJets);
    for_each_model_scalar([&]<typename T>(std::type_identity<T>) {
      e.make.template get<T>() = [](const ModelContext& c) { return std::unique_ptr<LoadContribution<T>>(new Model<T>(c)); };
    });
    add(std::move(e));
  }
  template <class Model>
  void add_load_contribution_double(std::string name, std::string description) {
    LoadEntry e = entry<LoadEntry>(std::move(name), std::move(description), ScalarSupport::kDoubleOnly);
    e.make.template get<double>() = [](const ModelContext& c) { return std::unique_ptr<LoadContribution<double>>(new Model(c)); };
    add(std::move(e));
  }

  /// Look-ups: throw std::invalid_argument naming the registered models when `name` is unknown.
  std::shared_ptr<const AerodynamicsEntry> aerodynamics(const std::string& name) const;
  std::shared_ptr<const InflowEntry> inflow(const std::string& name) const;
  std::shared_ptr<const LoadEntry> load_contribution(const std::string& name) const;
  bool has_aerodynamics(const std::string& name) const;
  bool has_inflow(const std::string& name) const;
  bool has_load_contribution(const std::string& name) const;

  std::vector<std::string> aerodynamics_names() const;
  std::vector<std::string> inflow_names() const;
  std::vector<std::string> load_contribution_names() const;

 private:
  template <class E>
  static E entry(std::string name, std::string description, ScalarSupport s) {
    E e;
    e.name = std::move(name);
    e.description = std::move(description);
    e.scalars = s;
    return e;
  }
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const AerodynamicsEntry>> aerodynamics_;
  std::map<std::string, std::shared_ptr<const InflowEntry>> inflow_;
  std::map<std::string, std::shared_ptr<const LoadEntry>> loads_;
};

/// The process-wide registry, with the built-in models registered on first use.
ModelRegistry& model_registry();

}  // namespace cyclo::rotor
