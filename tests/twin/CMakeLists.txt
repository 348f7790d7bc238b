wavetank_add_test(test_twin
  SOURCES test_shapes.cpp test_hydrostatics.cpp test_contacts.cpp test_waves_response.cpp
          test_stability.cpp test_broad_phase.cpp test_tank_presets.cpp test_floe_order.cpp
          test_integrator.cpp test_spawn_allowance.cpp test_crossing.cpp test_face_contact.cpp
          test_run_to_plateau.cpp
  LIBS wavetank_twin GSL::gsl nlohmann_json::nlohmann_json)
wavetank_add_test(test_twin_cli
  SOURCES test_twin_cli.cpp
  LIBS wavetank_twin nlohmann_json::nlohmann_json
  LABELS e2e)
# The switchable models (added mass, damping by the ice, second-order Stokes kinematics),
# hydrodynamics every N steps (hydrodynamics.every_steps).
wavetank_add_test(test_twin_models
  SOURCES test_added_mass.cpp test_wave_models.cpp test_held_hydro.cpp
  LIBS wavetank_twin nlohmann_json::nlohmann_json)
wavetank_add_test(test_twin_rafting
  SOURCES test_twin_rafting.cpp
  LIBS wavetank_twin nlohmann_json::nlohmann_json
  LABELS slow e2e)
wavetank_add_test(test_twin_granular
  SOURCES test_granular.cpp
  LIBS wavetank_twin nlohmann_json::nlohmann_json)
# The frame observer of simulate() (`wavetank synth run`).
wavetank_add_test(test_twin_frames
  SOURCES test_frame_observer.cpp
  LIBS wavetank_twin)
# The near feeder and the dry-floe skip (docs/twin.md "Field cases at speed").
# The seeded pose perturbation of placed floes (supply.heave_jitter_m, tilt_jitter_deg).
wavetank_add_test(test_twin_pose_jitter
  SOURCES test_pose_jitter.cpp
  LIBS wavetank_twin nlohmann_json::nlohmann_json)
wavetank_add_test(test_twin_feeder
  SOURCES test_feeder.cpp
  LIBS wavetank_twin nlohmann_json::nlohmann_json)
# The force-balance probes: barrier force and pile porosity (docs/twin.md "Force balance").
wavetank_add_test(test_twin_barrier
  SOURCES test_barrier_force.cpp
  LIBS wavetank_twin nlohmann_json::nlohmann_json)
# `study twin --feeder --seeds N`: the ensemble dt check (docs/performance.md 2a).
wavetank_add_test(test_twin_study
  SOURCES test_study.cpp
  LIBS wavetank_twin nlohmann_json::nlohmann_json)
