# SPDX-License-Identifier: Apache-2.0
torsion_core_module(config json_reader.cpp)
target_link_libraries(torsion_config PUBLIC nlohmann_json::nlohmann_json)
