# DLMCE — dim-light motion cues enhancement (thesis chapter 5, Fig. 5.1, Table 5.1).
# MODELS.md §5: R3 grey (n 0.4) → R4 → A3 → A4 (k = 1, 2, 3) → A5; output M ∈ [0, 1].
loomgraph: 1
name: dlmce
description: dim-light motion cues enhancement (thesis ch. 5)
fps: 120                    # τ = 8.33 ms (Table 5.1); the layers count time in frames
size: [96, 128]

params:
  n: 0.4                    # power-law exponent (5.2, Table 5.1)
  sigma: 4                  # low-pass decay σ in frame intervals (5.7) [choice]
  n_f: 3                    # low-pass taps, T' = n_f · τ (5.8)
  a: 0.2                    # adaptive threshold coefficient α (5.10)
  m: 3                      # frames of the E/I temporal mean (5.12) [choice]
  t_s: 0.35                 # S-cell firing threshold T_s (5.16)

inputs:
  luminance: frame

nodes:
  dark_adaptation:          # L layer, R3 grey, eq. 5.1–5.4
    layer: dark_adaptation_grey
    params: {n: $n}
    inputs:
      luminance: luminance

  constraint:               # P layer, R4, eq. 5.5–5.11
    layer: spatiotemporal_constraint
    params: {sigma: $sigma, n_f: $n_f, a: $a}
    inputs:
      l_o: dark_adaptation.l_o

  excitation:               # E/I layer, A3, eq. 5.12 (I = E)
    layer: temporal_mean
    params: {m: $m}
    inputs:
      p_o: constraint.p_o

  summation_1:              # S layer, A4, eq. 5.13–5.16, k = 1
    layer: spatiotemporal_summation
    params: {threshold: $t_s}
    inputs:
      e: excitation.e
      e_past: {from: excitation.e, delay: 1}
      i_past: {from: excitation.e, delay: 1}
  summation_2:              # k = 2
    layer: spatiotemporal_summation
    params: {threshold: $t_s}
    inputs:
      e: excitation.e
      e_past: {from: excitation.e, delay: 2}
      i_past: {from: excitation.e, delay: 2}
  summation_3:              # k = 3
    layer: spatiotemporal_summation
    params: {threshold: $t_s}
    inputs:
      e: excitation.e
      e_past: {from: excitation.e, delay: 3}
      i_past: {from: excitation.e, delay: 3}

  motion_cues:              # M layer, A5, eq. 5.17
    layer: temporal_summation
    inputs:
      s1: summation_1.fired
      s2: summation_2.fired
      s3: summation_3.fired

outputs:
  m: motion_cues.m
