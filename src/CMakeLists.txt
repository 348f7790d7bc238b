# One target per part; a part depends only on parts above it (DESIGN.md):
# core <- waves <- {transducers, twin, theory}; core <- video; report sits on top.
add_subdirectory(core)
add_subdirectory(waves)
add_subdirectory(theory)
add_subdirectory(transducers)
add_subdirectory(video)
add_subdirectory(twin)
add_subdirectory(report)
