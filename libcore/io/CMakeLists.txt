# SPDX-License-Identifier: Apache-2.0
# Owned by the io part: torsion_core_module(io <sources>) and its PUBLIC dependencies.
