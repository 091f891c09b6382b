#!/usr/bin/env bash
# docker.dockerfile_build_steps: docker/Dockerfile builds what CI proves, and its image has the
# layout the other docker tests assume.
#  - Stage "build" (debian:bookworm) runs exactly two commands: scripts/setup.sh, then
#    docker/build-in-image.sh after the whole source is copied. Nothing else builds.
#  - docker/build-in-image.sh is scripts/build.sh plus cmake --install, and scripts/build.sh
#    configures with the generator and build type of scripts/test.sh's full build.
#  - CI (.ci/run) runs scripts/test.sh, whose full ctest run has no label filter, so it runs
#    docker.build_in_image, which runs docker/build-in-image.sh as the image does.
#  - Stage "runtime" (debian:bookworm): a non-root USER, a HEALTHCHECK and a CMD; every COPY
#    source exists (in the repository, in the install prefix, or in a package setup.sh installs);
#    the COPY targets and PATH are the ones tests/docker/lib.sh maps (ImageMaps).
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
root="$IMUPOS_SOURCE_DIR"
dockerfile="$docker_dir/Dockerfile"

# Instructions, one per line (continuations joined, comments dropped): STAGE<TAB>INSTRUCTION.
awk '
  /^[[:space:]]*#/ { next }
  { line = cont $0; cont = "" }
  line ~ /\\[[:space:]]*$/ { sub(/\\[[:space:]]*$/, " ", line); cont = line; next }
  line ~ /^[[:space:]]*$/ { next }
  {
    gsub(/[[:space:]]+/, " ", line); sub(/^ /, "", line); sub(/ $/, "", line)
    if (toupper(line) ~ /^FROM /) { n = split(line, w, " "); stage = (n >= 4 && toupper(w[3]) == "AS") ? w[4] : "?" }
    print stage "\t" line
  }' "$dockerfile" >"$work/instructions"
sed 's/^/  /' "$work/instructions"

In() { awk -F'\t' -v s="$1" '$1 == s { print $2 }' "$work/instructions"; }
stages="$(awk -F'\t' '{ print $1 }' "$work/instructions" | uniq | tr '\n' ' ')"
[ "$stages" = "build runtime " ] || fail "stages are '$stages', expected 'build runtime ' (runtime last: the default target)"
for s in build runtime; do
  [ "$(In "$s" | head -n1)" = "FROM debian:bookworm AS $s" ] || fail "stage $s does not start FROM debian:bookworm"
done

# The build stage.
mapfile -t runs < <(In build | sed -n 's/^RUN //p')
[ "${#runs[@]}" -eq 2 ] && [ "${runs[0]}" = "scripts/setup.sh" ] && [ "${runs[1]}" = "docker/build-in-image.sh" ] \
  || fail "the build stage's RUN lines are '${runs[*]}'; exactly 'scripts/setup.sh' then 'docker/build-in-image.sh' expected"
In build | grep -n . | awk -F: '/COPY \. \./ { c = $1 } /RUN docker\/build-in-image.sh/ { r = $1 } END { exit (c && r && c < r) ? 0 : 1 }' \
  || fail "docker/build-in-image.sh must run after COPY . . (the whole source)"
echo "build stage: RUN scripts/setup.sh; RUN docker/build-in-image.sh"

# build-in-image.sh = scripts/build.sh + cmake --install.
script="$docker_dir/build-in-image.sh"
grep -q '"$root/scripts/build.sh"' "$script" || fail "docker/build-in-image.sh does not run scripts/build.sh"
grep -q '^cmake --install "$build_dir"' "$script" || fail "docker/build-in-image.sh does not install the build"
grep -q 'scripts/setup.sh' "$root/scripts/build.sh" || fail "scripts/build.sh does not run scripts/setup.sh"
Configure() {  # FILE: generator and build type of its `cmake -S` line(s) with a Ninja generator
  grep -E 'cmake -S .* -G' "$1" | grep -v -- '-DIMUPOS_SANITIZE=ON' | head -n1 \
    | grep -o -E -- '-G [A-Za-z]+|-DCMAKE_BUILD_TYPE=[A-Za-z]+' | tr '\n' ' '
}
ci_configure="$(Configure "$root/scripts/test.sh")"
image_configure="$(Configure "$root/scripts/build.sh")"
[ -n "$ci_configure" ] || fail "no full-build configure line found in scripts/test.sh"
[ "$ci_configure" = "$image_configure" ] \
  || fail "scripts/test.sh configures with '$ci_configure', scripts/build.sh (the image) with '$image_configure'"
echo "configure: '$image_configure' in scripts/build.sh (the image) and scripts/test.sh (CI)"

# CI runs the script through ctest.
grep -q 'scripts/test.sh' "$root/.ci/run" || fail ".ci/run does not run scripts/test.sh"
full_ctest="$(grep -E '^ctest --test-dir build ' "$root/scripts/test.sh" || true)"
[ -n "$full_ctest" ] || fail "scripts/test.sh has no full ctest run over build/"
# The one filter allowed leaves out the fleet tier (label fleet, run apart: docs/scaling.md).
if grep -q -E -- ' -L| -LE| -R| -E ' <<<"${full_ctest/ -LE fleet/}"; then
  fail "scripts/test.sh's full ctest run filters tests ($full_ctest): docker.build_in_image may not run in CI"
fi
grep -q 'imupos_docker_test(build_in_image build_in_image_test.sh' "$root/tests/docker/CMakeLists.txt" \
  || fail "tests/docker/CMakeLists.txt does not register docker.build_in_image"
grep -q '"$docker_dir/build-in-image.sh"' "$root/tests/docker/build_in_image_test.sh" \
  || fail "tests/docker/build_in_image_test.sh does not run docker/build-in-image.sh"
echo "CI: .ci/run -> scripts/test.sh -> ctest (unfiltered) -> docker.build_in_image -> docker/build-in-image.sh"

# The runtime stage.
user="$(In runtime | sed -n 's/^USER //p' | tail -n1)"
[ -n "$user" ] && [ "$user" != root ] && [ "$user" != 0 ] || fail "the runtime stage runs as '${user:-root}'"
In runtime | grep -q "useradd .*$user" || fail "the runtime stage does not create the user $user"
health="$(In runtime | sed -n 's/^HEALTHCHECK .*CMD \[\(.*\)\]$/\1/p')"
[ -n "$health" ] || fail "the runtime stage has no exec-form HEALTHCHECK"
In runtime | grep -q '^CMD \[' || fail "the runtime stage has no exec-form CMD"
In runtime | grep -q '^ENV PATH=/opt/imupos/bin:\$PATH$' || fail "PATH does not start with /opt/imupos/bin (lib.sh --path)"
prefix_default="$(sed -n 's/^prefix="${IMUPOS_IMAGE_PREFIX:-\(.*\)}"$/\1/p' "$script")"
[ "$prefix_default" = /opt/imupos ] || fail "docker/build-in-image.sh installs to '$prefix_default', not /opt/imupos"
while read -r _ a b c; do
  if [ "$a" = "--from=build" ]; then
    case "$b" in
      /opt/imupos) [ "$c" = /opt/imupos ] || fail "the install tree is copied to $c" ;;
      /usr/*)
        pkg="$(dpkg -S "$b" 2>/dev/null | cut -d: -f1)"
        [ -n "$pkg" ] || fail "COPY --from=build $b: no Debian package holds it"
        grep -q -w -- "$pkg" "$root/scripts/setup.sh" || fail "COPY --from=build $b: its package $pkg is not installed by scripts/setup.sh"
        echo "COPY --from=build $b ($pkg, installed by scripts/setup.sh) -> $c"
        ;;
      *) fail "COPY --from=build $b: neither the install tree nor a package file" ;;
    esac
  else
    [ -e "$root/$a" ] || fail "COPY $a: no such file in the repository"
    echo "COPY $a -> $b"
  fi
done < <(In runtime | grep '^COPY ')
# The layout tests/docker/lib.sh maps.
for copy in "COPY --from=build /usr/bin/fast-discovery-server /opt/imupos/bin/fast-discovery-server" \
            "COPY docker/config/imupos-container.yaml /etc/imupos/imupos.yaml" \
            "COPY docker/healthcheck.sh /opt/imupos/bin/imupos-healthcheck"; do
  In runtime | grep -q -x -F "$copy" || fail "the runtime stage lacks '$copy' (tests/docker/lib.sh ImageMaps assumes it)"
done
[ "$health" = '"/opt/imupos/bin/imupos-healthcheck", "--ready"' ] || fail "HEALTHCHECK is [$health]"
# The check reads its default paths: the container configuration must write there.
grep -q '^  heartbeat_file: /tmp/imupos-heartbeat$' "$docker_dir/config/imupos-container.yaml" &&
  grep -q '^  ready_file: /tmp/imupos-ready$' "$docker_dir/config/imupos-container.yaml" ||
  fail "the container configuration does not write the heartbeat and ready files the HEALTHCHECK reads"
[ -x "$docker_dir/healthcheck.sh" ] && [ -x "$script" ] || fail "docker/*.sh must be executable (COPY keeps the mode)"
pass "Dockerfile: the build stage runs what CI runs; the runtime stage is as the tests assume"
