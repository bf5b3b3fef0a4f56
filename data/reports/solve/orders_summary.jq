# The summary of data/reports/solve/orders/*.txt: one row per scene from the
# JSON reports of `enrich solve data/scenes/solve/orders/NAME.toml --engine
# mpfr:160 --report` (data/reports/regenerate orders). Input: the reports as
# one array (jq -s). Orders are the observed L2 and H1 orders of the last two
# levels; a row holds when `enrich solve`'s checks all hold (each order within
# 0.2 below its expected value, the quadrature within its share).
def pad($n): tostring | . + (" " * ([$n - length, 0] | max));
def fixed2: . * 100 | round / 100 | tostring | if test("\\.") then (if test("\\.[0-9]$") then . + "0" else . end) else . + ".00" end;
def ends: (.problem.left[0:1] | ascii_upcase) + "/" + (.problem.right[0:1] | ascii_upcase);
(["scene", "p", "m", "window", "ends", "levels", "L2 orders", "exp", "H1 orders", "exp", "points", "checks"] as $h
 | [$h[0] | pad(20)] + [$h[1] | pad(3)] + [$h[2] | pad(3)] + [$h[3] | pad(16)] + [$h[4] | pad(6)] + [$h[5] | pad(8)]
   + [$h[6] | pad(12)] + [$h[7] | pad(5)] + [$h[8] | pad(12)] + [$h[9] | pad(5)] + [$h[10] | pad(8)] + [$h[11]]
 | join("")),
(.[] | . as $r | ($r.levels | .[-2:]) as $last
 | [($r.scene | split("/") | last | sub("\\.toml$"; "") | pad(20)),
    ($r.p | pad(3)), ($r.m | pad(3)), ($r.window | pad(16)), (ends | pad(6)), ($r.levels | length | pad(8)),
    ($last | map(.order_l2 | fixed2) | join(" ") | pad(12)), ($r.expected_order_l2 | pad(5)),
    ($last | map(.order_h1 | fixed2) | join(" ") | pad(12)), ($r.expected_order_h1 | pad(5)),
    ($r.levels | map(.quadrature.points) | max | pad(8)),
    (if ($r.checks | to_entries | all(.value.holds)) then "hold" else "FAIL: " + ($r.checks | to_entries | map(select(.value.holds | not) | .key) | join(", ")) end)]
 | join(""))
,
([.[] | . as $r | select([$r.levels[-2:][] | (.order_l2 - $r.expected_order_l2), (.order_h1 - $r.expected_order_h1)] | any(. > 0.2))
  | $r.scene | split("/") | last | sub("\\.toml$"; "")] as $fast
 | if ($fast | length) > 0 then
     "\nfaster than Theorem 3.2's order by more than 0.2 at level 6 or 7 (pre-asymptotic: the local orders are still falling): " + ($fast | join(", "))
   else empty end)
