# SPDX-License-Identifier: Apache-2.0
# Owned by the encoder part: torsion_core_module(encoder <sources>) and its PUBLIC dependencies.
