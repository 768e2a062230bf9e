# The cells of a regime chart (plots/regime_chart.gp) from the CSV of
# `cylstab map --par KEY=A:B:STEP [--par KEY2=...]`: one line per grid cell
# (nu, KEY value), comma-separated,
#   nu,y,regime,differs,valid,v_scale,dnu,dy
# regime: the up sweep's (or the only sweep's) verdict as the index of
# plots/mode_map.gp (yaw-only 0, constant-roll 1, beating 2, irregular 3,
# diverged 4, unsettled 5, rest 6); differs: 1 where the up and down sweeps
# disagree as `cylstab map` counts it (another regime, or roll amplitudes
# apart by more than tol relative: cylstab_map_differs); valid: the larger
# validity level of the cell's sweeps (0, 1 past valid_angle, 2 past
# valid_angle_max); v_scale: velocity_ms / nu of the row (sqrt(g l));
# dnu, dy: the grid steps (the smallest spacing between neighbours in the
# file), the same on every line.
# Variables (awk -v): tol (hyst_tol, default 0.01); ykey: the key on the y
# axis (default: the column just before nu); slice: for a stack of two keys,
# the value of the other key to draw (default its first value).
#   awk -F, -v tol=0.01 -f plots/regime_cells.awk results/chart.csv
BEGIN {
  FS = ","
  if (tol == "")
    tol = 0.01
}
function regime_index(s) {
  return s == "yaw-only" ? 0 : s == "constant-roll" ? 1 : s == "beating" ? 2 : \
         s == "irregular" ? 3 : s == "diverged" ? 4 : s == "rest" ? 6 : 5
}
function abs(x) { return x < 0 ? -x : x }
NR == 1 {
  for (i = 1; i <= NF; i++)
    col[$i] = i
  inu = col["nu"]
  if (!inu || inu < 2) {
    print "regime_cells.awk: not the CSV of a map --par grid (no key column before nu)" > "/dev/stderr"
    exit 1
  }
  iy = ykey != "" ? col[ykey] : inu - 1
  if (!iy || iy >= inu) {
    print "regime_cells.awk: no key column '" ykey "' before nu" > "/dev/stderr"
    exit 1
  }
  is = inu == 3 ? (iy == 1 ? 2 : 1) : 0
  next
}
{
  if (is) {
    if (slice == "")
      slice = $is
    if ($is + 0 != slice + 0)
      next
  }
  nu = $inu; y = $iy; sw = $(inu + 2); reg = $(inu + 3)
  amp = $(inu + 4); val = $(inu + 9) + 0
  k = y SUBSEP nu
  if (!(k in seen)) {
    seen[k] = 1
    order[++n] = k
    cnu[k] = nu; cy[k] = y
    vs[k] = nu > 0 ? $(inu + 1) / nu : 0
  }
  if (sw == "down") {
    dreg[k] = reg; damp[k] = amp; dval[k] = val
  } else {
    ureg[k] = reg; uamp[k] = amp; uval[k] = val
  }
  # grid steps: the smallest spacing between neighbouring rows
  if (NR > 2) {
    d = abs(nu - pnu)
    if (d > 0 && (dnu == "" || d < dnu)) dnu = d
    d = abs(y - py)
    if (d > 0 && (dy == "" || d < dy)) dy = d
  }
  pnu = nu; py = y
}
END {
  if (dnu == "") dnu = 1
  if (dy == "") dy = 1
  for (i = 1; i <= n; i++) {
    k = order[i]
    up = k in ureg; down = k in dreg
    reg = up ? ureg[k] : dreg[k]
    differs = 0
    if (up && down) {
      if (ureg[k] != dreg[k])
        differs = 1
      else if (uamp[k] != "nan" && damp[k] != "nan") {
        a = uamp[k] + 0; b = damp[k] + 0
        m = abs(a) > abs(b) ? abs(a) : abs(b)
        differs = abs(a - b) > tol * m
      }
    }
    v = up ? uval[k] : dval[k]
    if (up && down && dval[k] > v) v = dval[k]
    printf "%s,%s,%d,%d,%d,%.12g,%.12g,%.12g\n", cnu[k], cy[k], \
           regime_index(reg), differs, v, vs[k], dnu, dy
  }
}
