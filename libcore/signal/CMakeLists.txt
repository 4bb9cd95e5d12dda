# SPDX-License-Identifier: Apache-2.0
# Owned by the signal part: torsion_core_module(signal <sources>) and its PUBLIC dependencies.
