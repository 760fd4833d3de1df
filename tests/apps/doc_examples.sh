#!/usr/bin/env bash
# doc_examples.sh COUNTERSWARM SOURCE_DIR WORK_DIR
#
# Runs every `counterswarm ...` example in the code blocks of README.md and docs/*.md
# (indented or fenced; `build/release/counterswarm` too, `\` continuations joined) and
# checks that it exits 0, so the docs stay true. Each example is shrunk to a small budget
# by the rules in shrink() (fewer steps, episodes, trials; a tiny PPO rollout); the
# examples of one doc run in order in their own folder under WORK_DIR (configs/ linked in),
# so an `eval` finds the run its doc's `train` example wrote. Nothing is skipped silently:
# synopsis lines (placeholders such as DIR or [--flag]) and the examples in SKIP are
# printed with their reason.
set -u
bin=$(realpath "$1") src=$(realpath "$2") work=$3

# Examples that cannot run here, by their exact text, with the reason.
declare -A SKIP=(
  ["counterswarm env describe perimeter --config runs/main-20261216-120000/config.toml"]="needs the run directory of a scripts/main-job run (about 6 minutes)"
)

# The small budget: smaller counts in place, then what a verb needs appended.
shrink() {
  local c=$1
  c=$(sed -E 's/--steps [0-9]+/--steps 16/; s/--episodes [0-9]+/--episodes 2/;
              s/--trials [0-9]+/--trials 1/; s/--agents [0-9,]+/--agents 10,20/;
              s/--sizes [0-9,]+/--sizes 3/' <<<"$c")
  case "$c" in
    *" dogfight train "*)
      c+=" --set league.generations=2 --set league.steps_per_generation=300"
      c+=" --set sac.learning_starts=50 --set sac.num_envs=1 --set sac.hidden=16 --quiet" ;;
    *" perimeter train "* | *" train "*)
      c+=" --set ppo.num_envs=1 --set ppo.rollout_steps=16 --set ppo.minibatch_size=64 --quiet"
      [[ $c == *--steps* ]] || c+=" --steps 16" ;;
    *" perimeter eval "* | *" eval "*)
      [[ $c == *--episodes* ]] || c+=" --episodes 2"
      [[ $c == *" perimeter eval "* && $c != *--sizes* ]] && c+=" --sizes 3"
      [[ $c == *" perimeter eval "* ]] && c+=" --quiet" ;;
    *" perimeter baselines"*) [[ $c == *--episodes* ]] || c+=" --episodes 2" ;;
    *" formation bench"*)
      [[ $c == *--trials* ]] || c+=" --trials 1"
      [[ $c == *--agents* ]] || c+=" --agents 10,20" ;;
    *" bench "*) [[ $c == *" -- "* ]] || c+=" --"; c+=" --benchmark_min_time=0.001" ;;
  esac
  echo "$c"
}

# "DOC<TAB>LINE<TAB>COMMAND" for every counterswarm line of a code block.
extract() {
  awk 'FNR == 1 { fenced = 0; cont = 0 }
       /^```/ { fenced = !fenced; next }
       {
         line = $0
         if (!fenced && line !~ /^    /) { cont = 0; next }
         sub(/^ +/, "", line)
         if (cont) { cmd = cmd " " line }
         else if (line ~ /^(build\/release\/)?counterswarm( |$)/) { cmd = line; at = FNR }
         else next
         if (cmd ~ /\\$/) { sub(/ *\\$/, "", cmd); cont = 1 }
         else { cont = 0; print FILENAME "\t" at "\t" cmd }
       }' "$@"
}

rm -rf "$work"
mkdir -p "$work"
pass=0 fail=0 skip=0
cd "$src"
while IFS=$'\t' read -r doc line cmd; do
  cmd=$(sed -E 's/ +#.*$//; s/ +$//' <<<"$cmd")   # drop a trailing comment
  here="$doc:$line"
  if [[ $cmd =~ \ \ +[^-\ ] ]]; then   # "counterswarm fly    scripted missions ..."
    echo "SKIP $here: $cmd  -- a list of verbs with descriptions, not an example"
    skip=$((skip + 1)); continue
  fi
  cmd=$(sed -E 's/  +/ /g' <<<"$cmd")
  if [[ -n ${SKIP[$cmd]+x} ]]; then
    echo "SKIP $here: $cmd  -- ${SKIP[$cmd]}"; skip=$((skip + 1)); continue
  fi
  words=" ${cmd//[^A-Za-z_ ]/ } "
  if [[ $cmd =~ [][{}\|\<] || $words =~ \ [A-Z][A-Z_]*\  ]]; then
    echo "SKIP $here: $cmd  -- a synopsis (placeholders), not an example"
    skip=$((skip + 1)); continue
  fi
  dir="$work/$(basename "$doc" .md)"
  if [[ ! -d $dir ]]; then
    mkdir -p "$dir/build/release"
    ln -s "$src/configs" "$dir/configs"
    ln -s "$bin" "$dir/build/release/counterswarm"
  fi
  run=$(shrink "$cmd")
  run="\"$bin\" ${run#*counterswarm }"
  start=$SECONDS
  if (cd "$dir" && eval "timeout 300 $run") >"$dir/out.log" 2>&1; then
    echo "PASS $here ($((SECONDS - start)) s): $cmd"; pass=$((pass + 1))
  else
    rc=$?
    echo "FAIL $here (exit $rc): $cmd"; echo "     ran: $run"
    sed 's/^/     | /' "$dir/out.log" | tail -n 15
    fail=$((fail + 1))
  fi
done < <(extract README.md docs/*.md)
echo "doc examples: $pass passed, $fail failed, $skip skipped"
[[ $pass -gt 0 && $fail -eq 0 ]]
