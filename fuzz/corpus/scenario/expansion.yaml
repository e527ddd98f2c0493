map: factory.yaml
robot:
  start: [11.975, 7.975]
  radius: 0.2
  speed: 0.8
roadmap:
  strategy: expansion
  nodes: 500
  min_separation: 0.5
  casting_distance: 1.0
activities:
  - plugin: rcll_machine
    name: machines
    pddl_action: use_machine
    options:
      machines: {file: factory.features.yaml, key: machines}
      reach: 0.6
task:
  groups:
    - name: delivery
      activities: [C-BS.output, C-CS1.input]
  precedence:
    - [C-BS.output, C-CS1.input]
planner: {kind: external, preset: popf, command: /opt/popf}
anytime: {initial_size: 1, step: 4, call_limit: 2, time_limit: 10}
