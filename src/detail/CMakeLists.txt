# Private helpers shared across folders (namespace plots::detail), included
# as "detail/NAME.h" by the core, the domains and the continuous module. Each
# library that uses them gets its own copy, compiled with hidden symbols: no
# library exports them and none calls another's. They hold no state (what
# is shared state, such as who is registering entries, lives in the library
# that owns it, behind a public function). Never installed.
plots_add_layer(plots_detail
  SOURCES json_fields.cpp sha256.cpp demonstration_json.cpp run_bookkeeping.cpp
  INTO plots plots_continuous)
