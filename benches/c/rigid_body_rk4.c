/* The cost floor of the FMU's physics step: the same 13-state rigid body as
   src/model (earth frame z up, body FLU, quaternion body -> earth, rotor table
   of docs/conventions.md, gyroscopic term +J_r w_r (q, -p, 0)), one classical
   RK4 step of 1 ms with the six rotor speeds held, quaternion renormalized,
   written the plainest way in C with no library but libm.

   `cargo xtask bench` runs it right after the criterion benchmark
   `rk4_step_1ms_hover` (benches/physics_step.rs), which times the same step on
   the same airframe (Table 3 with g = 9.98, hover, no ground), so that the two
   figures can be read as a ratio on whatever machine runs them.

   The wrench is recomputed from the rotor speeds in each of the four stages,
   as a straightforward implementation of dx/dt = f(x, w) does; the Rust plant
   computes it once per rotor command, so the baseline is, if anything, the
   slower of the two by those 24 multiply-adds per stage.

   Build and run:  gcc -O2 -o rigid_body_rk4 rigid_body_rk4.c -lm && ./rigid_body_rk4 [steps] [repeats]
   Times `repeats` runs of `steps` steps each and prints their nanoseconds per
   step ("runs: ..."), then their median, with the final state, which must still be a hover at
   the origin (the state is printed so that the loop cannot be optimized
   away). */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

enum { N = 13, ROTORS = 6 };

/* Not M_PI: strict ISO C with _POSIX_C_SOURCE (for clock_gettime) does not declare it. */
static const double PI = 3.14159265358979323846;

/* State layout, as RigidBodyState::to_array: x y z, vx vy vz, q0 q1 q2 q3, p q r. */
enum { X = 0, V = 3, Q = 6, W = 10 };

typedef struct {
  double mass, g, inertia[3], rotor_inertia;
  /* Rows: thrust, roll, pitch and yaw torque per squared rotor speed. */
  double alloc[4][ROTORS];
  double spin[ROTORS];
} Airframe;

/* Paper Table 3, converted from per rpm^2 to per (rad/s)^2, with its g = 9.98. */
static Airframe table3(void) {
  const double azimuth_deg[ROTORS] = {-30, -90, -150, 150, 90, 30};
  const double spin[ROTORS] = {+1, -1, +1, -1, +1, -1}; /* +1: counter-clockwise seen from above */
  const double rpm = PI / 30.0; /* rad/s per rpm */
  const double c_t = 1.4865e-6 / (rpm * rpm), c_tau = 2.925e-7 / (rpm * rpm), arm = 0.3;
  Airframe a = {.mass = 6.38, .g = 9.98, .inertia = {0.14822, 0.053208, 0.29239}, .rotor_inertia = 3.357e-5};
  for (int i = 0; i < ROTORS; i++) {
    double angle = azimuth_deg[i] * PI / 180.0;
    /* Rotor at arm (cos a, sin a, 0): its thrust's moment is c_t w^2 arm (sin a, -cos a, 0),
       its drag torque -spin c_tau w^2 about body z. */
    a.alloc[0][i] = c_t;
    a.alloc[1][i] = c_t * arm * sin(angle);
    a.alloc[2][i] = -c_t * arm * cos(angle);
    a.alloc[3][i] = -spin[i] * c_tau;
    a.spin[i] = spin[i];
  }
  return a;
}

static void derivative(const Airframe *a, const double w[ROTORS], const double s[N], double ds[N]) {
  double u[4] = {0, 0, 0, 0}, spin_sum = 0;
  for (int i = 0; i < ROTORS; i++) {
    double w2 = w[i] * w[i];
    for (int k = 0; k < 4; k++) u[k] += a->alloc[k][i] * w2;
    spin_sum += a->spin[i] * w[i];
  }
  const double h = a->rotor_inertia * spin_sum; /* rotor angular momentum along body z */
  const double q0 = s[Q], q1 = s[Q + 1], q2 = s[Q + 2], q3 = s[Q + 3];
  const double p = s[W], q = s[W + 1], r = s[W + 2];

  for (int k = 0; k < 3; k++) ds[X + k] = s[V + k];
  /* Thrust along body z, seen in the earth frame: the third column of Q(q). */
  const double t_m = u[0] / a->mass;
  ds[V] = t_m * 2 * (q0 * q2 + q1 * q3);
  ds[V + 1] = t_m * 2 * (q2 * q3 - q0 * q1);
  ds[V + 2] = t_m * (q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3) - a->g;
  /* dq/dt = 1/2 q (x) (0, p, q, r) */
  ds[Q] = 0.5 * (-q1 * p - q2 * q - q3 * r);
  ds[Q + 1] = 0.5 * (q0 * p + q2 * r - q3 * q);
  ds[Q + 2] = 0.5 * (q0 * q - q1 * r + q3 * p);
  ds[Q + 3] = 0.5 * (q0 * r + q1 * q - q2 * p);
  /* J dnu/dt = tau - nu x (J nu) - nu x (0, 0, h) */
  const double *J = a->inertia;
  const double jp = J[0] * p, jq = J[1] * q, jr = J[2] * r;
  ds[W] = (u[1] - (q * jr - r * jq) - q * h) / J[0];
  ds[W + 1] = (u[2] - (r * jp - p * jr) + p * h) / J[1];
  ds[W + 2] = (u[3] - (p * jq - q * jp)) / J[2];
}

static void rk4_step(const Airframe *a, const double w[ROTORS], double s[N], double dt) {
  double k1[N], k2[N], k3[N], k4[N], tmp[N];
  derivative(a, w, s, k1);
  for (int i = 0; i < N; i++) tmp[i] = s[i] + 0.5 * dt * k1[i];
  derivative(a, w, tmp, k2);
  for (int i = 0; i < N; i++) tmp[i] = s[i] + 0.5 * dt * k2[i];
  derivative(a, w, tmp, k3);
  for (int i = 0; i < N; i++) tmp[i] = s[i] + dt * k3[i];
  derivative(a, w, tmp, k4);
  for (int i = 0; i < N; i++) s[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  double norm = sqrt(s[Q] * s[Q] + s[Q + 1] * s[Q + 1] + s[Q + 2] * s[Q + 2] + s[Q + 3] * s[Q + 3]);
  for (int i = Q; i < Q + 4; i++) s[i] /= norm;
}

static double seconds(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

static int by_value(const void *a, const void *b) {
  const double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

enum { MAX_REPEATS = 101 };

int main(int argc, char **argv) {
  const long steps = argc > 1 ? atol(argv[1]) : 2000000;
  const int repeats = argc > 2 ? atoi(argv[2]) : 11;
  if (steps <= 0 || repeats < 1 || repeats > MAX_REPEATS) {
    fprintf(stderr, "usage: %s [steps > 0] [repeats in 1..%d]\n", argv[0], MAX_REPEATS);
    return 1;
  }
  const Airframe a = table3();
  double s[N] = {0};
  s[Q] = 1.0; /* level, nose along earth +x, at rest at the origin */
  const double hover = sqrt(a.mass * a.g / (6.0 * a.alloc[0][0]));
  double w[ROTORS];
  for (int i = 0; i < ROTORS; i++) w[i] = hover;

  double ns[MAX_REPEATS];
  for (int r = 0; r < repeats; r++) {
    const double start = seconds();
    for (long k = 0; k < steps; k++) rk4_step(&a, w, s, 1e-3);
    ns[r] = 1e9 * (seconds() - start) / steps;
  }
  printf("runs:");
  for (int r = 0; r < repeats; r++) printf(" %.1f", ns[r]);
  printf("\n");
  qsort(ns, repeats, sizeof ns[0], by_value);

  printf("C baseline, one RK4 step of 1 ms: %.1f ns/step median of %d runs of %ld steps (min %.1f, max %.1f; "
         "hover at %.1f rad/s, final z = %.3e m, q0 = %.15f)\n",
         ns[repeats / 2], repeats, steps, ns[0], ns[repeats - 1], hover, s[X + 2], s[Q]);
  return 0;
}
