#!/usr/bin/env bash
# docker.healthcheck: docker/healthcheck.sh (the image's HEALTHCHECK) against a real service.
# In a container it looks at PID 1 and the container's own network namespace; here it is told
# the service's pid (IMUPOS_HEALTH_PID) and sees the host's sockets, so the domains are ones no
# other test or service uses.
#   healthcheck_test.sh DOMAIN OTHER_DOMAIN
# Healthy while the service runs on DOMAIN; unhealthy for OTHER_DOMAIN (no participant there),
# for a pid that is not imupos-service, for a stopped (SIGSTOP) service, and once it has exited.
domain="${1:?DOMAIN}"
other="${2:?OTHER_DOMAIN}"
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
InOwnNetns "$0" "$@"
check="$docker_dir/healthcheck.sh"

Health() { IMUPOS_HEALTH_PID="$1" sh "$check" "$2" >"$work/health.out" 2>&1; }

printf 'service:\n  dds_profile: network_udp\n' >"$work/service.yaml"  # the container's
Start service.log "$IMUPOS_BIN_SERVICE" --config "$work/service.yaml" --domain "$domain"
service_pid=$started

healthy=0
for _ in $(seq 100); do
  if Health "$service_pid" "$domain"; then healthy=1; break; fi
  sleep 0.1
done
[ "$healthy" -eq 1 ] || { cat "$work/health.out" "$work/service.log"; fail "not healthy while the service runs on domain $domain"; }
echo "healthy: imupos-service (pid $service_pid) on domain $domain"

! Health "$service_pid" "$other" || fail "healthy on domain $other, where no participant runs"
echo "unhealthy on domain $other: $(cat "$work/health.out")"
! Health "$$" "$domain" || fail "healthy for pid $$, which is bash, not imupos-service"
echo "unhealthy for another program: $(cat "$work/health.out")"
! Health "$service_pid" abc || fail "accepted a domain that is not a number"

kill -STOP "$service_pid"
stopped=0
for _ in $(seq 50); do
  if ! Health "$service_pid" "$domain"; then stopped=1; break; fi
  sleep 0.1
done
kill -CONT "$service_pid"
[ "$stopped" -eq 1 ] || fail "healthy while the service is stopped by SIGSTOP"
echo "unhealthy while stopped: $(cat "$work/health.out")"

Stop "$service_pid"
[ "$stop_code" -eq 0 ] || fail "imupos-service stopped with exit $stop_code"
! Health "$service_pid" "$domain" || fail "healthy after the service exited"
echo "unhealthy after exit: $(cat "$work/health.out")"
pass "the health check tells a running service on its domain from every failure above"
