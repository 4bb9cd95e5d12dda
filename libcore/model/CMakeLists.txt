# SPDX-License-Identifier: Apache-2.0
# Owned by the model part: torsion_core_module(model <sources>) and its PUBLIC dependencies.
