# C^M = sup_x ||M^-1(x)||_inf (Corollary 3.1): the enclosure `enrich prove`
# certifies over the whole domain beside the sampled value `enrich audit`
# reports (a lower bound, at its breakpoints and 4 points per element).
# Input: [audit report, prove report].
def sci: tostring | if test("e") then (split("e") | (.[0] | .[0:4]) + "e" + .[1]) else .[0:8] end;
def pad(n): tostring | . + (" " * ([n - length, 0] | max));
.[0].scenes as $audit | .[1].scenes as $prove |
"scene                                          audit (sampled)        prove: lo                  prove: hi                  relative width  argmax",
( $prove[] as $p
  | ($p.claims[] | select(.name == "C_M")) as $c
  | ([$audit[] | select(.scene == $p.scene)] | first) as $a
  | ($p.scene | ltrimstr("data/scenes/") | pad(46)) + " "
    + (if $a then ($a.C_M | tostring | pad(22)) else ("-" | pad(22)) end) + " "
    + (if $c.enclosure then ($c.enclosure.lo | pad(26)) + " " + ($c.enclosure.hi | pad(26)) + " "
         + ((($c.enclosure.hi | tonumber) - ($c.enclosure.lo | tonumber)) / ($c.enclosure.hi | tonumber) | sci | pad(15)) + " "
         + ($c.argmax | tostring)
       else $c.status + ": " + ($c.note // "") end)
)
