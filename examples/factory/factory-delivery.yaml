# taws example scenario for a generated factory (seed 7)
# Deliver a work-piece: pick it at C-BS's output, put it into C-CS1, pick the result and put it into C-DS.
# Doorways are hard constraints (never stop there); first-aid spots soft ones.
map: factory.yaml
robot:
  start: [11.975, 7.975]
  radius: 0.2
  speed: 0.8
roadmap:
  strategy: batch
  nodes: 3000
  k: 12
  sampler: halton
  seed: 1
activities:
  - plugin: rcll_machine
    name: machines
    pddl_action: use_machine
    options:
      machines: {file: factory.features.yaml, key: machines}
      reach: 0.6
preferences:
  - plugin: zone
    name: safety
    options:
      regions:
        - {name: door_1, kind: hard, shape: disc, x: 9.640695967896379, y: 8.183747810341869, radius: 1.3}
        - {name: door_2, kind: hard, shape: disc, x: 16.56436061779279, y: 7.151744207040191, radius: 1.3}
        - {name: first_aid_1, kind: soft, shape: disc, x: 9.04069596789638, y: 1.5438857913140593, radius: 1, profile: epsilon, epsilon: 0.5}
        - {name: first_aid_2, kind: soft, shape: disc, x: 10.240695967896379, y: 12.521855717247586, radius: 1, profile: epsilon, epsilon: 0.5}
        - {name: first_aid_3, kind: soft, shape: disc, x: 17.16436061779279, y: 2.7711009385485283, radius: 1, profile: epsilon, epsilon: 0.5}
task:
  groups:
    - name: delivery
      activities: [C-BS.output, C-CS1.input, C-CS1.output, C-DS.input]
  precedence:
    - [C-BS.output, C-CS1.input]
    - [C-CS1.input, C-CS1.output]
    - [C-CS1.output, C-DS.input]
sampler:
  separation_radius: 0.0
  seed: 1
anytime:
  initial_size: 1
  step: 4
  call_limit: 2
  time_limit: 10
