# Placeholder until this part lands: an empty interface target so apps/ can link to it.
add_library(wavetank_twin INTERFACE)
target_link_libraries(wavetank_twin INTERFACE wavetank_core)
