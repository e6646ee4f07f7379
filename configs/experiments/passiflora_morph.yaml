# The paper's morphing experiment (§4.2) on the shipped real developmental series.
# FDA-QC morphing along a heteroblastic series: successive leaves of one Passiflora edulis vine
# (plant Pedu1 of Chitwood & Otoni 2017), from the juvenile, unlobed leaves low on the vine to
# the first three-lobed adult leaves. Each consecutive pair is registered (SRVF), mapped
# (LBS + overlap correction) and morphed in K steps: frames f_tau, per-face area change dA and
# orientation change dp. Outlines are rebuilt from the leaves' 20-harmonic elliptic Fourier
# descriptors (data/passiflora/PROVENANCE.md); the EFD normalisation removes leaf size, so the
# morph shows shape change, not absolute growth (docs/morphing.md).
#   fdaqc run configs/experiments/passiflora_morph.yaml --out runs/passiflora_morph
# Paths are relative to this file.
task: morph
dataset:
  manifest: ../../data/passiflora/manifest_vines.csv
  n_samples: 200
  use_landmarks: false
morph:
  # Node numbers count from the shoot tip (docs/morphing.md), so the order of production by the
  # shoot apex, juvenile to adult, is decreasing node number.
  series: [Pedu1_8_1, Pedu1_7_1, Pedu1_6_1, Pedu1_5_1, Pedu1_4_1]
  steps: 5
registrar: {type: shift_sparse_dp}
mesher: {type: distmesh}
beltrami_solver: {type: lbs_cholmod}
# Consecutive leaves of this vine differ a lot (a sinus opens between nodes 7 and 5), so the
# harmonic map folds hard (d_QC near 0.5). The paper's truncate_smooth then makes a bijective
# map whose arg mu keeps the seams of the folded one, and the growth maps show them;
# laplacian_smooth smooths mu over the mesh instead and untangles the few faces left at a
# sinus apex (docs/qc.md, docs/morphing.md).
overlap_corrector: {type: laplacian_smooth}
