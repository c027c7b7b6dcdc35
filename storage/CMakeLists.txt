# The study file: SQLite schema, connection and the study's reads and writes.
add_library(bridgemc_storage STATIC
  sample_checksum.cpp
  schema.cpp
  schema_objects.cpp
  sqlite_db.cpp
  study_file.cpp
  migrations.cpp
  store_checks.cpp
  study_queries.cpp
  study_reader.cpp
  study_store.cpp
  study_writer.cpp
)
add_library(bridgemc::storage ALIAS bridgemc_storage)
target_include_directories(bridgemc_storage PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The engine's public face only (bridgemc/effect_kind.hpp, the one table of effect kinds, and
# bridgemc/config_error.hpp): the engine's internals are not on storage's include path.
target_link_libraries(bridgemc_storage PUBLIC bridgemc::engine_api)
# xxHash (Debian's libxxhash-dev): the configuration's digest and the samples' checksums.
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
target_link_libraries(bridgemc_storage PUBLIC SQLite::SQLite3 PRIVATE PkgConfig::XXHASH)
