# The crossings of curves (CSV files of `cylstab curve`: nu,KEY,...) with
# the lines KEY = q for q in the list `probes` (awk -v probes="a b c"), by
# linear interpolation between consecutive points of a curve; then, per
# line, the probes: midway between consecutive crossings, and 0.1 below the
# first and above the last. Output lines:
#   cross FILE q nu          a crossing
#   probe q nu               a point to name the region at
#   fold FILE nu q / label FILE LABEL nu q   the labelled points
BEGIN { FS = ","; nq = split(probes, Q, " ") }
FNR == 1 { prev = 0; next }
{
  nu = $1 + 0; q = $2 + 0
  if ($NF != "") printf "label %s %s %.6g %.6g\n", FILENAME, $NF, nu, q
  if (prev)
    for (k = 1; k <= nq; k++) {
      v = Q[k] + 0
      if ((pq - v) * (q - v) < 0 || (q == v && pq != v)) {
        x = pnu + (nu - pnu) * (v - pq) / (q - pq)
        printf "cross %s %s %.6f\n", FILENAME, Q[k], x
        n[k]++; X[k, n[k]] = x
      }
    }
  pnu = nu; pq = q; prev = 1
}
END {
  for (k = 1; k <= nq; k++) {
    m = n[k] + 0
    for (i = 1; i <= m; i++)           # sort the crossings of line k
      for (j = i + 1; j <= m; j++)
        if (X[k, j] < X[k, i]) { t = X[k, i]; X[k, i] = X[k, j]; X[k, j] = t }
    if (m == 0) continue
    printf "probe %s %.4f\n", Q[k], X[k, 1] - 0.1
    for (i = 1; i < m; i++)
      if (X[k, i + 1] - X[k, i] > 0.004)
        printf "probe %s %.4f\n", Q[k], (X[k, i] + X[k, i + 1]) / 2
    printf "probe %s %.4f\n", Q[k], X[k, m] + 0.1
  }
}
