# One line per row of a `cylstab map --par KEY=...` CSV (one key): the up
# sweep's main beating band (its longest run of beating speeds, first and
# last speed; "-" when none) and how many speeds beat in all, the same for
# the down sweep, the up sweep's first speed of constant roll (the roll
# onset; the grid's first speed when it starts there) and the first speed
# past it where the motion is yaw-only again, and the number of speeds where
# the sweeps disagree (as plots/regime_cells.awk counts them, hyst_tol =
# tol). Speeds in nu.
#   awk -v tol=0.01 -f analyses/regime_chart/table.awk results/regime_chart/mu.csv
BEGIN { FS = ","; if (tol == "") tol = 0.01 }
function abs(x) { return x < 0 ? -x : x }
# the end of a run of beating in sweep s of row y
function close_run(s, y) {
  if (len[s, y] > best[s, y]) {
    best[s, y] = len[s, y]; from[s, y] = start[s, y]; to[s, y] = last[s, y]
  }
  len[s, y] = 0
}
NR == 1 {
  key = $1
  print key, "up_band", "up_beating", "down_band", "down_beating", \
        "roll_onset_up", "yaw_again_up", "n_disagree"
  next
}
{
  y = $1; nu = $2; sw = $4; reg = $5; amp = $6
  if (!(y in seen)) { seen[y] = 1; order[++n] = y }
  if (reg == "beating") {
    if (len[sw, y] == 0) start[sw, y] = nu
    len[sw, y]++; last[sw, y] = nu; count[sw, y]++
  } else
    close_run(sw, y)
  if (sw == "up") {
    if (reg == "constant-roll" && !(y in on)) on[y] = nu
    if (reg == "yaw-only" && (y in on) && !(y in back)) back[y] = nu
    ureg[y, nu] = reg; uamp[y, nu] = amp
  } else if (sw == "down" && (y, nu) in ureg) {
    d = ureg[y, nu] != reg
    if (!d && amp != "nan" && uamp[y, nu] != "nan") {
      a = uamp[y, nu] + 0; b = amp + 0
      m = abs(a) > abs(b) ? abs(a) : abs(b)
      d = abs(a - b) > tol * m
    }
    nd[y] += d
  }
}
function band(s, y) { return best[s, y] > 0 ? from[s, y] "-" to[s, y] : "-" }
END {
  for (i = 1; i <= n; i++) {
    y = order[i]
    close_run("up", y); close_run("down", y)
    print y, band("up", y), count["up", y] + 0, band("down", y), \
          count["down", y] + 0, (y in on ? on[y] : "-"), \
          (y in back ? back[y] : "-"), nd[y] + 0
  }
}
