# Placeholder until this part lands: an empty interface target so apps/ can link to it.
add_library(wavetank_transducers INTERFACE)
target_link_libraries(wavetank_transducers INTERFACE wavetank_core)
