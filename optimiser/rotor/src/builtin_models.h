// The built-in models: one line each. A model's own file defines the function named here, which
// registers it (registry.h); the registry calls every one of them the first time it is used.
//
// CYCLO_BUILTIN_MODEL(register_NAME)
CYCLO_BUILTIN_MODEL(register_attached_aerodynamics)
CYCLO_BUILTIN_MODEL(register_uniform_inflow)
CYCLO_BUILTIN_MODEL(register_quasi_steady_table_aerodynamics)
CYCLO_BUILTIN_MODEL(register_dynamic_stall_aerodynamics)
CYCLO_BUILTIN_MODEL(register_dmst_inflow)
CYCLO_BUILTIN_MODEL(register_inertial_loads)
CYCLO_BUILTIN_MODEL(register_no_inflow)
CYCLO_BUILTIN_MODEL(register_vortex_aerodynamics)
