# Sharpness of Lemma 3.3–3.5's bounds: the largest value `enrich run` samples
# (the scene's points, k ≤ its derivatives, the exact engine where the scene
# lists it, else its most precise engine) against the supremum over every
# element that `enrich prove` encloses (k ≤ p). Input: [run report, prove report].
def engine_rank: if . == "exact" then 1e9 elif startswith("mpfr:") then (.[5:] | tonumber) elif . == "long-double" then 64 else 53 end;
def pad(n): tostring | . + (" " * ([n - length, 0] | max));
.[0].scenes as $run | .[1].scenes as $prove |
"scene                                          bound   sampled (run)  engine     sup over elements (prove)                  sup - sampled",
( range(0; $prove | length) as $i
  | ($run[] | select(.scene == $prove[$i].scene)) as $r
  | ( ["bound-3.5", "lemma-3.3"], ["bound-3.15", "lemma-3.4"], ["bound-3.19", "lemma-3.5"] ) as [$claim, $check]
  | ($prove[$i].claims[] | select(.name == $claim)) as $c
  | ([$r.results[] | select(.check == $check and .sharpness != null)] | sort_by(.engine | engine_rank) | last) as $s
  | ($prove[$i].scene | ltrimstr("data/scenes/") | pad(46)) + " " + ($claim | ltrimstr("bound-") | pad(7)) + " "
    + (if $s then ($s.sharpness | tostring | .[0:12] | pad(14)) + " " + ($s.engine | pad(10)) else ("-" | pad(14)) + " " + ("-" | pad(10)) end) + " "
    + (if $c.sharpness then (if $c.sharpness.exact then $c.sharpness.value else "[" + $c.sharpness.lo + ", " + $c.sharpness.hi + "]" end) else $c.status end | pad(42)) + " "
    + (if $c.sharpness and $s then (($c.sharpness.hi | tonumber) - $s.sharpness | tostring) else "-" end)
)
