# Placeholder until this part lands: an empty interface target so apps/ can link to it.
add_library(wavetank_video INTERFACE)
target_link_libraries(wavetank_video INTERFACE wavetank_core)
