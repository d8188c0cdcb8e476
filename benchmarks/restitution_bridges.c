/*
 * Bridges et al. (1984) velocity-dependent coefficient of restitution for the
 * REBOUND peer benchmark (benchmarks/rebound_peer.py).
 *
 *     eps_n(v_n) = min(1, (|v_n| / v_c)^exponent),   exponent = -0.234
 *
 * in the simulation's units (here r = 1, Omega = 1, so v_c = 0.3959 r Omega).
 *
 * REBOUND calls the coefficient of restitution once for every collision that it
 * actually resolves (reb_collision_resolve_hardsphere returns early, without calling
 * it, for a pair that is no longer overlapping or already receding), so the call
 * counter below is the number of impacts.  It is read from Python through ctypes.
 *
 * Built at benchmark time by rebound_peer.py:
 *     gcc -O2 -shared -fPIC -o librestitution_bridges.so restitution_bridges.c -lm
 *
 * The first argument is REBOUND's `const struct reb_simulation*`; it is not used, so
 * it is declared as an opaque pointer and no REBOUND header is needed.
 */
#include <math.h>
#include <stdint.h>

static double bridges_vc = 0.3959;
static double bridges_exponent = -0.234;
static int64_t bridges_calls = 0;

void bridges_set_params(double vc, double exponent) {
    bridges_vc = vc;
    bridges_exponent = exponent;
}

int64_t bridges_get_count(void) { return bridges_calls; }

void bridges_reset_count(void) { bridges_calls = 0; }

/* Signature expected by REBOUND: double (*)(const struct reb_simulation*, double). */
double bridges_cor(const void *sim, double v) {
    (void)sim;
    bridges_calls++;
    const double x = fabs(v) / bridges_vc;
    if (x <= 1.0) {
        return 1.0;
    }
    return pow(x, bridges_exponent);
}
