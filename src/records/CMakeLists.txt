# The records graspcell writes and reads back, one struct and one JSON form
# each (docs/outputs.md): the stages' output files, results.jsonl rows, and
# the run's summary and trial files. Depends only on the stage types it
# serialises, nlohmann_json and io.
add_library(graspcell_records json.cpp grasps.cpp results.cpp run_files.cpp fields.cpp)
graspcell_library(graspcell_records)
target_link_libraries(graspcell_records PUBLIC graspcell_io graspcell_model graspcell_plan graspcell_physics
                      nlohmann_json::nlohmann_json)
graspcell_warnings(graspcell_records)
