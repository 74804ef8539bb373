# Private helpers shared across folders (namespace plots::detail), compiled
# into the core library and included as "detail/NAME.h" by the core, the
# domains and the continuous module. Never installed.
target_sources(plots PRIVATE json_fields.cpp sha256.cpp)
