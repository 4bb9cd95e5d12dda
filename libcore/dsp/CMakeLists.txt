# SPDX-License-Identifier: Apache-2.0
# Owned by the dsp part: torsion_core_module(dsp <sources>) and its PUBLIC dependencies.
