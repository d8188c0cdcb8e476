$schema: "https://json-schema.org/draft/2020-12/schema"
title: ringsim workflow configuration
description: >
  Configuration of the Salo, Schmidt & Spahn (2001) reproduction workflow. Units: particle
  radius r, orbital frequency Omega. Every key is typed and range-checked; unknown keys are
  rejected (additionalProperties: false), so a typo stops the workflow before any job.
type: object
additionalProperties: false
required: [run_label, paper_quality, steady, table1, transport, table2, examples, overstability, selfgravity]

$defs:
  omegaz_value:
    type: number
    minimum: 1.0
    maximum: 10.0
    description: vertical frequency ratio Omega_z/Omega (>= 1; the paper uses 1.0, 2.0, 3.6)
  tau_value:
    type: number
    exclusiveMinimum: 0
    maximum: 20.0
    description: dynamical optical depth tau (> 0)
  positive_number:
    type: number
    exclusiveMinimum: 0
    maximum: 100000
  nonneg_number:
    type: number
    minimum: 0
    maximum: 100000
  rho_value:
    type: number
    minimum: 10
    maximum: 10000
    description: "internal particle density rho [kg m^-3] (the paper: 225, 300, 360, 450)"
  lambda_box:
    type: number
    minimum: 1
    maximum: 100
    description: box size in Toomre wavelengths lambda_cr
  rho_list:
    type: array
    minItems: 1
    uniqueItems: true
    items: {$ref: "#/$defs/rho_value"}
  omegaz_list:
    type: array
    minItems: 1
    uniqueItems: true
    items: {$ref: "#/$defs/omegaz_value"}
  tau_list:
    type: array
    minItems: 1
    uniqueItems: true
    items: {$ref: "#/$defs/tau_value"}
  seed_list:
    type: array
    minItems: 1
    uniqueItems: true
    items: {type: integer, minimum: 0, maximum: 4294967295}
  example_point:
    type: object
    additionalProperties: false
    required: [omegaz, tau]
    properties:
      omegaz: {$ref: "#/$defs/omegaz_value"}
      tau: {$ref: "#/$defs/tau_value"}
  box_length:
    type: integer
    minimum: 20
    maximum: 100000
    description: radial box size L_x [r] (an integer, it appears in file names)
  os_run:
    type: object
    additionalProperties: false
    required: [omegaz, tau, lx, orbits]
    properties:
      omegaz: {$ref: "#/$defs/omegaz_value"}
      tau: {$ref: "#/$defs/tau_value"}
      lx: {$ref: "#/$defs/box_length"}
      orbits: {$ref: "#/$defs/positive_number"}
  rule_resources:
    type: object
    additionalProperties: false
    properties:
      threads:
        type: integer
        minimum: 1
        maximum: 256
        description: threads (cores) per job
      mem_mb:
        type: integer
        minimum: 100
        maximum: 1000000
        description: memory per job in MB
      runtime:
        description: >
          wall-clock limit per job in minutes (times the attempt number), a list of
          minutes per attempt (the last entry for every later attempt), or "auto"
          (simulation rules only: the cost model of benchmarks/workflow_cost.py for each
          job, times a safety factor, times the attempt number)
        oneOf:
          - type: integer
            minimum: 1
            maximum: 20160
          - type: array
            minItems: 1
            items: {type: integer, minimum: 1, maximum: 20160}
          - const: auto

properties:
  run_label:
    type: string
    minLength: 1
    maxLength: 200
    description: short label written into the provenance of every product
  paper_quality:
    type: boolean
    description: >
      true only for the full-statistics configuration; false marks every product as
      not paper quality

  steady:
    type: object
    description: steady-state runs (docs §5.1)
    additionalProperties: false
    required: [omegaz, tau, n, orbits, relax, seeds, law, vc_ratio]
    properties:
      omegaz:
        type: array
        minItems: 1
        uniqueItems: true
        items: {$ref: "#/$defs/omegaz_value"}
      tau:
        type: array
        minItems: 1
        uniqueItems: true
        items: {$ref: "#/$defs/tau_value"}
      n:
        type: integer
        minimum: 50
        maximum: 10000000
        description: number of particles per run
      orbits:
        type: number
        exclusiveMinimum: 0
        maximum: 100000
        description: >
          orbits averaged after the relaxation (total simulated time = relax + orbits;
          at least two error blocks)
      relax:
        type: number
        minimum: 0
        maximum: 100000
        description: orbits of relaxation before averaging starts
      block_orbits:
        type: [number, "null"]
        exclusiveMinimum: 0
        maximum: 10000
        default: null
        description: >
          block length in orbits for the block-average standard errors (ringsim steady
          and measure; null: the commands' default)
      frames_per_orbit:
        type: [integer, "null"]
        minimum: 20
        maximum: 100000
        multipleOf: 20
        default: null
        description: >
          event-loop frames per orbit, a multiple of 20 (results do not depend on it;
          null: the simulator's default)
      seeds:
        type: array
        minItems: 1
        uniqueItems: true
        items:
          type: integer
          minimum: 0
          maximum: 4294967295
      law:
        type: string
        enum: [bridges, constant, bridges_x]
        description: coefficient-of-restitution law (docs §2)
      vc_ratio:
        type: number
        exclusiveMinimum: 0
        maximum: 100
        description: v_c / v_B of the Bridges et al. law
      epsilon:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.5
        description: constant coefficient of restitution eps_n (used only with law constant)

  table1:
    type: object
    description: >
      rows of Table I (steady-state columns); every value must also be in the steady grid
    additionalProperties: false
    required: [omegaz, tau]
    properties:
      omegaz:
        type: array
        minItems: 1
        uniqueItems: true
        items: {$ref: "#/$defs/omegaz_value"}
      tau:
        type: array
        minItems: 1
        uniqueItems: true
        items: {$ref: "#/$defs/tau_value"}

  transport:
    type: object
    description: >
      transport-coefficient runs (docs §5.2-5.4) with the Bridges law at steady.vc_ratio;
      every omegaz and tau must also be in the steady grid (its p(tau) relation gives p_c)
    additionalProperties: false
    required: [omegaz, tau, n, seeds, bulk, heat, tderiv]
    properties:
      omegaz: {$ref: "#/$defs/omegaz_list"}
      tau: {$ref: "#/$defs/tau_list"}
      extra:
        type: array
        default: []
        description: >
          extra tau values for single Omega_z/Omega (e.g. the large tau that the
          Omega_z/Omega = 1.0 overstability survey needs), each also in the steady grid
        items:
          type: object
          additionalProperties: false
          required: [omegaz, tau]
          properties:
            omegaz: {$ref: "#/$defs/omegaz_value"}
            tau: {$ref: "#/$defs/tau_list"}
      n:
        type: integer
        minimum: 50
        maximum: 10000000
        description: particles per run (square box; keep it below the overstable wavelengths)
      seeds: {$ref: "#/$defs/seed_list"}
      bulk:
        type: object
        description: bulk viscosity, ringsim bulk (docs §5.2)
        additionalProperties: false
        required: [relax, orbits, amplitude, kick_every]
        properties:
          relax: {$ref: "#/$defs/nonneg_number", description: orbits before the first kick}
          orbits: {$ref: "#/$defs/positive_number", description: "orbits of kicked evolution"}
          amplitude: {$ref: "#/$defs/positive_number", description: "A_v [r Omega] (paper: 2)"}
          kick_every: {$ref: "#/$defs/positive_number", description: orbits between kicks}
      heat:
        type: object
        description: heat conductivity, ringsim heat (docs §5.3)
        additionalProperties: false
        required: [relax, orbits, amplitude, block_orbits]
        properties:
          relax: {$ref: "#/$defs/nonneg_number", description: orbits of relaxation}
          orbits: {$ref: "#/$defs/positive_number", description: orbits time-averaged}
          amplitude:
            type: number
            exclusiveMinimum: 0
            exclusiveMaximum: 1
            description: "A_eps of v_c(x) = v_B [1 + A_eps cos(2 pi x/L_x)] (paper: 0.2)"
          block_orbits: {$ref: "#/$defs/positive_number", description: error block length}
      tderiv:
        type: object
        description: temperature derivatives, ringsim tderiv (docs §5.4)
        additionalProperties: false
        required: [relax, steady_orbits, perturbations, cycle_orbits, factors]
        properties:
          relax: {$ref: "#/$defs/nonneg_number", description: orbits of relaxation}
          steady_orbits: {$ref: "#/$defs/positive_number", description: "orbits of the unperturbed steady segment"}
          perturbations:
            type: integer
            minimum: 2
            maximum: 1000
            description: perturbations per scaling factor
          cycle_orbits: {$ref: "#/$defs/positive_number", description: orbits per perturbation}
          factors:
            type: array
            minItems: 2
            uniqueItems: true
            items: {type: number, exclusiveMinimum: 0, maximum: 10}
            description: velocity scaling factors f (paper 0.5-2.0, 11 values)
          samples:
            type: string
            enum: [relaxation, all]
            default: relaxation
            description: >
              intervals that may enter the fits: each relaxation up to its first passage
              into the steady band (relaxation), or every interval in the window (all)

  table2:
    type: object
    description: >
      Table II (docs §5.5) at one tau: each vc_ratio other than steady.vc_ratio gets its own
      steady runs at steady_tau (for beta; must include tau) and bulk/heat runs at tau
    additionalProperties: false
    required: [tau, omegaz, vc_ratio, steady_tau]
    properties:
      tau: {$ref: "#/$defs/tau_value"}
      omegaz: {$ref: "#/$defs/omegaz_list"}
      vc_ratio:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0, maximum: 100}
      steady_tau: {$ref: "#/$defs/tau_list"}

  examples:
    type: object
    description: >
      the (omegaz, tau) points shown in the example figures 7-10; each must be in the
      transport grid
    additionalProperties: false
    required: [bulk, heat, tderiv]
    properties:
      bulk: {$ref: "#/$defs/example_point"}
      heat: {$ref: "#/$defs/example_point"}
      tderiv: {$ref: "#/$defs/example_point"}

  analysis:
    type: object
    description: >
      analysis choices of the products (no simulation depends on them); every key has a
      default
    additionalProperties: false
    default: {}
    properties:
      zeta_variant:
        enum: [smoothed, plain]
        default: smoothed
        description: >
          bulk-viscosity fit of the products (Tables I, II, the coefficient table, Figs.
          13, 14, 17): smoothed (the estimate, compression low-passed to the kicked mode)
          or plain (zone by zone, diluted by zone noise in small boxes)
      betacr_band:
        type: object
        description: >
          68 % bands of the beta_cr comparison: coefficient tables sampled within their
          errors (0 samples: no bands)
        additionalProperties: false
        default: {}
        properties:
          samples: {type: integer, minimum: 0, maximum: 100000, default: 100}
          seed: {type: integer, minimum: 0, maximum: 4294967295, default: 1}

  overstability:
    type: object
    description: large-box overstability runs (docs §6.1) and the beta_cr comparison (docs §7)
    additionalProperties: false
    required: [ly, relax, seed, kmax, surveys, fig02c, fig03, fig04b]
    properties:
      ly: {$ref: "#/$defs/positive_number", description: "azimuthal box size [r]"}
      kmax:
        type: integer
        minimum: 1
        maximum: 1000
        description: >
          highest seeded and recorded radial wavenumber (the runs use round(L_x/4) zones,
          which must be >= 2 kmax for every L_x; the paper: 30)
      relax: {$ref: "#/$defs/nonneg_number", description: orbits before the seed}
      seed: {type: integer, minimum: 0, maximum: 4294967295}
      surveys:
        type: array
        minItems: 1
        description: onset surveys, one per Omega_z/Omega (orbits after the seed)
        items:
          type: object
          additionalProperties: false
          required: [omegaz, tau, lx, orbits]
          properties:
            omegaz: {$ref: "#/$defs/omegaz_value"}
            tau: {$ref: "#/$defs/tau_list"}
            lx: {$ref: "#/$defs/box_length"}
            orbits: {$ref: "#/$defs/positive_number"}
      fig02c: {$ref: "#/$defs/os_run"}
      fig03: {$ref: "#/$defs/os_run"}
      fig04b:
        type: object
        additionalProperties: false
        required: [omegaz, tau, lx, orbits]
        properties:
          omegaz: {$ref: "#/$defs/omegaz_list"}
          tau: {$ref: "#/$defs/tau_value"}
          lx: {$ref: "#/$defs/box_length"}
          orbits: {$ref: "#/$defs/positive_number"}

  selfgravity:
    type: object
    description: >
      self-gravitating large-box runs of the paper's Section 2 (docs §6.2): identical
      particles of internal density rho and radius r = r_rho / rho, surface density
      (4/3) rho r tau, box in Toomre wavelengths lambda_cr; gravity kicks every frame.
      A run is named by (rho, tau, impact law, sizes, gravity variant, L_x, L_y); a run that
      several products ask for runs to the longest of their orbits
    additionalProperties: false
    required: [tau, r_rho, lx_lambda, ly_lambda, relax, orbits, seed, frames_per_orbit, elastic_below, contact_time_s, sizes, fig01, fig02ab, fig03, fig04a, fig04b, fig05, gravity_cut, wake_history]
    properties:
      tau: {$ref: "#/$defs/tau_value"}
      r_rho:
        type: number
        exclusiveMinimum: 0
        maximum: 100000
        description: "product r rho [kg m^-2] (the paper: 450, so sigma = 840 kg m^-2 at tau = 1.4)"
      lx_lambda: {$ref: "#/$defs/lambda_box", description: "radial box size in lambda_cr (the paper: 10)"}
      ly_lambda:
        type: number
        minimum: 0.5
        maximum: 100
        description: "azimuthal box size in lambda_cr, every run but those of wide_box (the paper: 4)"
      wide_box:
        type: object
        additionalProperties: false
        required: [rho, ly_lambda]
        description: >
          the main-series runs (Figs. 1, 2a/b, 4a, 4b) at these densities get this
          azimuthal box instead of ly_lambda, e.g. the paper's 4 lambda_cr where the wakes
          are inclined ~20 deg (rho = 450), in a config that otherwise saves time with 2
        properties:
          rho: {$ref: "#/$defs/rho_list"}
          ly_lambda:
            type: number
            minimum: 0.5
            maximum: 100
            description: azimuthal box size in lambda_cr of those runs
      relax: {$ref: "#/$defs/nonneg_number", description: orbits with gravity before the seed}
      orbits: {$ref: "#/$defs/positive_number", description: orbits after the seed (Figs. 1, 2a/b, 4a)}
      seed: {type: integer, minimum: 0, maximum: 4294967295}
      frames_per_orbit:
        type: integer
        minimum: 20
        maximum: 10000
        multipleOf: 20
        description: frames per orbit = gravity kicks per orbit (the kick interval)
      elastic_below:
        type: number
        minimum: 0
        maximum: 10
        description: >
          runs with a constant eps_n: impacts slower than this many v_B are elastic
          (prevents inelastic collapse of the event-driven engine in dense clumps)
      contact_time_s:
        type: number
        minimum: 0
        maximum: 1000
        description: >
          runs with a constant eps_n: contact time t_c [s] of the TC model, an impact is
          elastic when either partner had another impact less than t_c before (bounds the
          dissipation rate of dense clumps; 0 = off)
      sizes:
        type: object
        additionalProperties: false
        required: [r_min, r_max, q]
        description: >
          the power-law size distribution n(r) ∝ r^-q of the size-distribution runs (the
          paper: 0.5-5 m, q = 3); every side of the box must be >= 12 r_max
        properties:
          r_min: {type: number, exclusiveMinimum: 0, maximum: 100, description: "smallest radius [m]"}
          r_max: {type: number, exclusiveMinimum: 0, maximum: 100, description: "largest radius [m]"}
          q: {type: number, minimum: 0, maximum: 10, description: power-law exponent}
      gravity_cut:
        type: object
        additionalProperties: false
        required: [rho, orbits, rcut_lambda]
        description: >
          runs with gravity only from particles within r_cut (no mesh; the
          paper's "gravity limited to one lambda_cr", for rho = 450); drawn in Fig. 4a.
          The direct sum over ~4 tau (lambda_cr / r)^2 neighbours makes them the costliest
        properties:
          rho:
            type: array
            uniqueItems: true
            items: {$ref: "#/$defs/rho_value"}
          orbits: {$ref: "#/$defs/positive_number", description: orbits after the seed}
          rcut_lambda:
            type: number
            exclusiveMinimum: 0
            maximum: 50
            description: "r_cut in lambda_cr (the paper: 1); at most half of L_y"
          lx_lambda:
            $ref: "#/$defs/lambda_box"
            description: "radial box of the cut runs in lambda_cr (default: selfgravity.lx_lambda)"
      fig04b:
        type: object
        additionalProperties: false
        required: [rho]
        description: "Fig. 4b's vertical-only (F_z) self-gravity run (the paper: rho = 300)"
        properties:
          rho: {$ref: "#/$defs/rho_value"}
      wake_history:
        type: object
        additionalProperties: false
        required: [rho, every]
        description: >
          the wakes' history (wake_history.csv/.pdf): the full-gravity main-series runs at
          these densities also store x, y, v_x every `every` orbits (this changes nothing
          in the runs), and the product gives the wakes' pitch and wavelength at each
          snapshot and their time means (the paper: ~20 deg, ~lambda_cr at rho = 450)
        properties:
          rho: {$ref: "#/$defs/rho_list"}
          every:
            type: number
            minimum: 0.05
            maximum: 100
            description: snapshot spacing [orbits], a whole number of 0.05-orbit intervals
      fig01:
        type: object
        additionalProperties: false
        required: [rho]
        description: Fig. 1, top and side views and v_x profile at the end of each run
        properties:
          rho: {$ref: "#/$defs/rho_list"}
      fig02ab:
        type: object
        additionalProperties: false
        required: [rho]
        description: Figs. 2a/2b, profiles over the last orbit, full and vertical-only gravity
        properties:
          rho: {$ref: "#/$defs/rho_value"}
      fig03:
        type: object
        additionalProperties: false
        required: [rho, lx_lambda, orbits]
        description: Fig. 3 (left), frequency against wavelength with self-gravity
        properties:
          rho: {$ref: "#/$defs/rho_value"}
          lx_lambda: {$ref: "#/$defs/lambda_box"}
          orbits: {$ref: "#/$defs/positive_number"}
      fig04a:
        type: object
        additionalProperties: false
        required: [rho]
        description: Fig. 4a, the rms radial velocity against time
        properties:
          rho: {$ref: "#/$defs/rho_list"}
      fig05:
        type: object
        additionalProperties: false
        required: [rho, tau, vc_ratio, lx_lambda, orbits, size_distribution]
        description: Fig. 5, onset against tau for several v_c/v_B, and size distributions
        properties:
          rho: {$ref: "#/$defs/rho_value"}
          tau: {$ref: "#/$defs/tau_list"}
          vc_ratio:
            type: array
            minItems: 1
            uniqueItems: true
            items: {$ref: "#/$defs/positive_number"}
          lx_lambda: {$ref: "#/$defs/lambda_box"}
          orbits: {$ref: "#/$defs/positive_number"}
          size_distribution:
            type: object
            additionalProperties: false
            required: [tau, vc_ratio, epsilon]
            description: >
              runs with the selfgravity.sizes distribution at this tau: one per Bridges
              v_c/v_B and one per constant eps_n (the paper: v_c/v_B = 1 and eps_n = 0.1)
            properties:
              tau: {$ref: "#/$defs/tau_value"}
              vc_ratio:
                type: array
                uniqueItems: true
                items: {$ref: "#/$defs/positive_number"}
              epsilon:
                type: array
                uniqueItems: true
                items: {type: number, minimum: 0, maximum: 1}
              lx_lambda:
                $ref: "#/$defs/lambda_box"
                description: "radial box of the size-distribution runs in lambda_cr (default: fig05.lx_lambda)"

  resources:
    type: object
    description: per-rule threads, memory (MB) and runtime (minutes)
    additionalProperties: false
    default: {}
    properties:
      simulate:
        $ref: "#/$defs/rule_resources"
        default: {threads: 1, mem_mb: 2000, runtime: 60}
      measure:
        $ref: "#/$defs/rule_resources"
        default: {threads: 1, mem_mb: 2000, runtime: 10}
      combine:
        $ref: "#/$defs/rule_resources"
        default: {threads: 1, mem_mb: 2000, runtime: 10}
      paper:
        $ref: "#/$defs/rule_resources"
        default: {threads: 1, mem_mb: 2000, runtime: 10}
      transport:
        $ref: "#/$defs/rule_resources"
        default: {threads: 1, mem_mb: 2000, runtime: 60}
      overstability:
        $ref: "#/$defs/rule_resources"
        default: {threads: 1, mem_mb: 4000, runtime: 240}
      selfgravity:
        $ref: "#/$defs/rule_resources"
        default: {threads: 1, mem_mb: 4000, runtime: 480}
