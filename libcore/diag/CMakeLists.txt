# SPDX-License-Identifier: Apache-2.0
# Owned by the diag part: torsion_core_module(diag <sources>) and its PUBLIC dependencies.
