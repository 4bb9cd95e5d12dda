# SPDX-License-Identifier: Apache-2.0
# The daemon wires libcore to plugins and to DDS: dds (publisher, IDL), pipeline (loader, threads,
# rings), history (trend database), app (main, config, lifecycle). Order matters: app links what the others define.
add_subdirectory(dds)
add_subdirectory(history)
add_subdirectory(pipeline)
add_subdirectory(app)
