#!/usr/bin/env bash
# Checks the #include lines of the framework and the plugins against the module graph that
# CMake declares (cmake/FdaqcModules.cmake writes it to <build>/fdaqc_modules.txt):
#
#   1. the declared module graph has no cycle;
#   2. a module includes another module (`#include "fdaqc/<module>/..."`) only if it links it,
#      PUBLIC when the include is in one of its public headers (framework/include/fdaqc/<m>/);
#      the framework includes no plugin (`plugins/...`);
#   3. a module or plugin target includes an external library's headers (`<Eigen/...>`,
#      `<cholmod.h>`, `<ceres/...>`) only if it links that library, PUBLIC from a public header;
#   4. every dependency a target declares is used (a PUBLIC one from a public header);
#   5. every source and header under framework/src/<m>/ and framework/include/fdaqc/<m>/ belongs
#      to module <m>, and every plugin source to exactly one plugin target (or to a plugin
#      switched off for a missing optional library).
#
# Usage: scripts/check_modules.sh [build/release | build/release/fdaqc_modules.txt]
#        scripts/check_modules.sh --self-test   (proves that each rule fails on a broken graph)
# Runs as the `module_graph` and `module_graph_rejects_violations` tests of ctest. Prints one
# line per violation (file:line: what) and exits 1 if there is any.
set -euo pipefail

check_graph() {
  local graph=$1
  [ -d "$graph" ] && graph=$graph/fdaqc_modules.txt
  if [ ! -f "$graph" ]; then
    echo "check_modules: $graph: no module graph (configure the build first)" >&2
    return 2
  fi
  local root="" errors=0
  declare -A kind=() deps=() scope_of=() switched_off=() files_of=() unit_of_file=() vis_of_file=() owner=()
  local -a units=() headers=()
  local tag a b c d
  while read -r tag a b c d; do
    case $tag in
      root) root=$a ;;
      header) headers+=("$a"); owner[$a]=$b ;;
      unit) units+=("$a"); kind[$a]=$b ;;
      dep)
        deps[$a]+="$b:$c:$d "
        scope_of[$a:$c:$d]=$b
        ;;
      file)
        if [ -n "${unit_of_file[$c]:-}" ] && [ "${unit_of_file[$c]}" != "$a" ]; then
          echo "$c: in two targets (${unit_of_file[$c]} and $a)"
          errors=$((errors + 1))
        fi
        files_of[$a]+="$c "
        unit_of_file[$c]=$a
        vis_of_file[$c]=$b
        ;;
      off) switched_off[$a]=1 ;;
      "#"* | "") ;;
      *) echo "$graph: unknown line '$tag $a $b $c $d'" >&2; return 2 ;;
    esac
  done <"$graph"
  cd "$root"

  # 1. No cycle among the declared module dependencies (tsort names a loop if there is one).
  local edges="" u entry
  for u in "${units[@]}"; do
    [ "${kind[$u]}" = module ] || continue
    edges+="$u $u"$'\n'
    for entry in ${deps[$u]:-}; do
      IFS=: read -r _ dkind dname <<<"$entry"
      [ "$dkind" = module ] && edges+="$dname $u"$'\n'
    done
  done
  local tsort_out
  if ! tsort_out=$(printf '%s' "$edges" | tsort 2>&1 >/dev/null) || [ -n "$tsort_out" ]; then
    echo "module graph: cycle among the declared dependencies:"
    printf '%s\n' "$tsort_out" | sed 's/^/  /'
    errors=$((errors + 1))
  fi

  declare -A used=() used_public=()
  local file line text inc m target h scope vis
  for u in "${units[@]}"; do
    for file in ${files_of[$u]:-}; do
      if [ ! -f "$file" ]; then
        echo "$file: listed for $u but missing"
        errors=$((errors + 1))
        continue
      fi
      vis=${vis_of_file[$file]}
      while IFS=: read -r line text; do
        if [[ $text =~ \#[[:space:]]*include[[:space:]]*\"fdaqc/([a-z_]+)/ ]]; then
          m=${BASH_REMATCH[1]}
          [ "$m" = "$u" ] && continue
          if [ -z "${kind[$m]:-}" ] || [ "${kind[$m]}" != module ]; then
            echo "$file:$line: includes fdaqc/$m/, which is no module"
            errors=$((errors + 1))
            continue
          fi
          if [ "${kind[$u]}" = plugin ]; then
            scope=${scope_of[$u:external:fdaqc_framework]:-${scope_of[$u:module:$m]:-}}
          else
            scope=${scope_of[$u:module:$m]:-}
          fi
          used[$u:module:$m]=1
          [ "$vis" = public ] && used_public[$u:module:$m]=1
          if [ -z "$scope" ]; then
            echo "$file:$line: $u includes module $m but does not link it"
            errors=$((errors + 1))
          elif [ "$vis" = public ] && [ "$scope" != PUBLIC ]; then
            echo "$file:$line: public header of $u includes module $m, which $u links PRIVATE"
            errors=$((errors + 1))
          fi
        elif [[ $text =~ \#[[:space:]]*include[[:space:]]*\"plugins/ ]]; then
          if [ "${kind[$u]}" = module ]; then
            echo "$file:$line: the framework (module $u) includes a plugin"
            errors=$((errors + 1))
          fi
        elif [[ $text =~ \#[[:space:]]*include[[:space:]]*\<([^\>]+)\> ]]; then
          inc=${BASH_REMATCH[1]}
          for h in "${headers[@]}"; do
            [[ $inc =~ $h ]] || continue
            target=${owner[$h]}
            scope=${scope_of[$u:external:$target]:-}
            used[$u:external:$target]=1
            [ "$vis" = public ] && used_public[$u:external:$target]=1
            if [ -z "$scope" ]; then
              echo "$file:$line: $u includes <$inc> but does not link $target"
              errors=$((errors + 1))
            elif [ "$vis" = public ] && [ "$scope" != PUBLIC ]; then
              echo "$file:$line: public header of $u includes <$inc>, but $u links $target PRIVATE"
              errors=$((errors + 1))
            fi
          done
        fi
      done < <(grep -nE '^[[:space:]]*#[[:space:]]*include[[:space:]]*[<"]' "$file" || true)
    done
  done

  # 4. Every declared dependency is used; PUBLIC ones from a public header.
  local owned
  for u in "${units[@]}"; do
    for entry in ${deps[$u]:-}; do
      IFS=: read -r scope m target <<<"$entry"
      if [ "$m" = external ]; then
        owned=0
        for h in "${headers[@]}"; do [ "${owner[$h]}" = "$target" ] && owned=1; done
        [ $owned = 1 ] || continue  # no header to recognise it by (fdaqc_framework, ...)
      fi
      if [ -z "${used[$u:$m:$target]:-}" ]; then
        echo "$u: links $target but no file of it includes it"
        errors=$((errors + 1))
      elif [ "$scope" = PUBLIC ] && [ -z "${used_public[$u:$m:$target]:-}" ] &&
        [ "${kind[$u]}" = module ]; then
        echo "$u: links $target PUBLIC but only its sources include it (make it PRIVATE)"
        errors=$((errors + 1))
      fi
    done
  done

  # 5. Every file in a module folder belongs to that module; every plugin source to a target.
  local dir folder
  for dir in framework/src framework/include/fdaqc; do
    [ -d "$dir" ] || continue
    while read -r file; do
      folder=${file#"$dir"/}
      folder=${folder%%/*}
      if [ "${unit_of_file[$file]:-}" != "$folder" ]; then
        if [ -z "${unit_of_file[$file]:-}" ]; then
          echo "$file: not in the source list of module $folder (framework/CMakeLists.txt)"
        else
          echo "$file: listed for ${unit_of_file[$file]}, but lies in the folder of $folder"
        fi
        errors=$((errors + 1))
      fi
    done < <(find "$dir" -mindepth 2 \( -name '*.cpp' -o -name '*.h' \) | sort)
  done
  if [ -d plugins ]; then
    while read -r file; do
      if [ -z "${unit_of_file[$file]:-}" ] && [ -z "${switched_off[$file]:-}" ]; then
        echo "$file: in no plugin target (plugins/CMakeLists.txt)"
        errors=$((errors + 1))
      fi
    done < <(find plugins -name '*.cpp' | sort)
  fi

  local n_modules=0
  for u in "${units[@]}"; do [ "${kind[$u]}" = module ] && n_modules=$((n_modules + 1)); done
  if [ $errors -gt 0 ]; then
    echo "check_modules: $errors violation(s) of the module graph ($graph)"
    return 1
  fi
  echo "check_modules: ${#units[@]} targets (${n_modules} modules), no cycle, every include" \
    "declared with its visibility, every dependency used"
}

self_test() {
  # A tree with one violation of each rule; the check must fail and name each of them.
  local dir
  dir=$(mktemp -d)
  trap 'rm -rf "$dir"' RETURN
  mkdir -p "$dir"/framework/include/fdaqc/{a,b,c} "$dir"/framework/src/{a,b} "$dir"/plugins/p
  printf '#include "fdaqc/c/c.h"\n#include <Eigen/Core>\n' >"$dir/framework/include/fdaqc/a/a.h"
  printf '#include "fdaqc/a/a.h"\n#include "plugins/p/p.h"\n' >"$dir/framework/src/a/a.cpp"
  printf '#include "fdaqc/a/a.h"\n' >"$dir/framework/include/fdaqc/b/b.h"
  printf '#include "fdaqc/b/b.h"\n#include <cholmod.h>\n' >"$dir/framework/src/b/b.cpp"
  printf '// not listed\n' >"$dir/framework/src/b/forgotten.cpp"
  printf '#pragma once\n' >"$dir/framework/include/fdaqc/c/c.h"
  printf '#include <ceres/ceres.h>\n' >"$dir/plugins/p/p.cpp"
  cat >"$dir/graph.txt" <<EOF
root $dir
header ^Eigen/ Eigen3::Eigen
header ^cholmod fdaqc_cholmod
header ^ceres/ Ceres::ceres
unit a module
unit b module
unit c module
unit p plugin
dep a PRIVATE module b
dep a PRIVATE external Eigen3::Eigen
dep b PUBLIC module a
dep b PUBLIC module c
dep p PUBLIC external fdaqc_framework
file a public framework/include/fdaqc/a/a.h
file a private framework/src/a/a.cpp
file b public framework/include/fdaqc/b/b.h
file b private framework/src/b/b.cpp
file c public framework/include/fdaqc/c/c.h
file p private plugins/p/p.cpp
EOF
  local out status=0
  out=$(check_graph "$dir/graph.txt") || status=$?
  local expected=(
    "cycle among the declared dependencies"
    "a.h:1: a includes module c but does not link it"
    "a.h:2: public header of a includes <Eigen/Core>, but a links Eigen3::Eigen PRIVATE"
    "a.cpp:2: the framework (module a) includes a plugin"
    "b.cpp:2: b includes <cholmod.h> but does not link fdaqc_cholmod"
    "p.cpp:1: p includes <ceres/ceres.h> but does not link Ceres::ceres"
    "b: links c but no file of it includes it"
    "forgotten.cpp: not in the source list of module b"
  )
  local missing=0 e
  for e in "${expected[@]}"; do
    if ! grep -qF -- "$e" <<<"$out"; then
      echo "self-test: the check did not report: $e"
      missing=$((missing + 1))
    fi
  done
  if [ $status -ne 1 ]; then
    echo "self-test: the check exited $status on a broken graph (expected 1)"
    missing=$((missing + 1))
  fi
  if [ $missing -gt 0 ]; then
    printf 'check output was:\n%s\n' "$out"
    return 1
  fi
  echo "check_modules self-test: all ${#expected[@]} planted violations reported, exit status 1"
}

if [ "${1:-}" = "--self-test" ]; then
  self_test
else
  check_graph "${1:-build/release}"
fi
