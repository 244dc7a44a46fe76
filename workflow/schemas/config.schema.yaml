$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Configuration of the undulate reproduction. Every section belongs to one
  package; unknown keys are errors so that a typo cannot pass silently.
type: object
additionalProperties: false
required: [results_dir, kinematics]
properties:
  results_dir:
    type: string
    description: Folder (relative to the working directory) that receives every output.
  kinematics:
    type: object
    additionalProperties: true
  reduced_model:
    type: object
    additionalProperties: true
  ib_solver:
    type: object
    additionalProperties: true
