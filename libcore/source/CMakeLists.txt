# SPDX-License-Identifier: Apache-2.0
# The source plugin interface: the C ABI (source_api.h, no dependencies) and the C++ helpers plugin
# authors use (plugin.hpp). Linked into every plugin module; hidden visibility so a module exports
# only its torsion_source_entry.
torsion_core_module(source plugin.cpp)
target_link_libraries(torsion_source PUBLIC torsion_config)
set_target_properties(torsion_source PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
