$schema: "https://json-schema.org/draft/2020-12/schema"
title: ringsim workflow configuration
description: >
  Configuration of the Salo, Schmidt & Spahn (2001) reproduction workflow. Units: particle
  radius r, orbital frequency Omega. Every key is typed and range-checked; unknown keys are
  rejected (additionalProperties: false), so a typo stops the workflow before any job.
type: object
additionalProperties: false
required: [run_label, paper_quality, steady, table1]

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
        type: integer
        minimum: 1
        maximum: 20160
        description: wall-clock limit per job in minutes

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
    description: steady-state runs (SPEC section 5.1)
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
        description: coefficient-of-restitution law (SPEC section 2)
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
