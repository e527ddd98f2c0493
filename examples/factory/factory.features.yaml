style: factory
seed: 7
resolution: 0.05
size_cells: [480, 320]
size_m: [24, 16]
origin: [0, 0, 0]
unknown_border: false
wall_thickness: 0.2
repairs: 0
building: [0, 0, 24, 16]
rooms:
  - {name: hall 1, rect: [0.2, 0.2, 9.540696, 15.8], centre: [4.870348, 8]}
  - {name: hall 2, rect: [9.740696, 0.2, 16.464361, 15.8], centre: [13.102528, 8]}
  - {name: hall 3, rect: [16.664361, 0.2, 23.8, 15.8], centre: [20.23218, 8]}
doors:
  - {x: 9.640696, y: 8.183748, width: 2, yaw: 1.57079632679}
  - {x: 16.564361, y: 7.151744, width: 2, yaw: 1.57079632679}
machines:
  - name: C-BS
    type: BS
    centre: [5.129219, 2.700306]
    size: [0.7, 0.35]
    yaw: 1.57079632679
    input: {normal: [1, 0], point: [5.704219, 2.700306]}
    output: {normal: [-1, 0], point: [4.554219, 2.700306]}
  - name: C-CS1
    type: CS
    centre: [21.222368, 10.77844]
    size: [0.7, 0.35]
    yaw: 1.57079632679
    input: {normal: [-1, 0], point: [20.647368, 10.77844]}
    output: {normal: [1, 0], point: [21.797368, 10.77844]}
  - name: C-CS2
    type: CS
    centre: [14.494034, 3.021147]
    size: [0.7, 0.35]
    yaw: 1.57079632679
    input: {normal: [-1, 0], point: [13.919034, 3.021147]}
    output: {normal: [1, 0], point: [15.069034, 3.021147]}
  - name: C-RS1
    type: RS
    centre: [1.754035, 2.654748]
    size: [0.7, 0.35]
    yaw: 0
    input: {normal: [0, 1], point: [1.754035, 3.229748]}
    output: {normal: [0, -1], point: [1.754035, 2.079748]}
  - name: C-RS2
    type: RS
    centre: [7.282453, 5.377917]
    size: [0.7, 0.35]
    yaw: 1.57079632679
    input: {normal: [-1, 0], point: [6.707453, 5.377917]}
    output: {normal: [1, 0], point: [7.857453, 5.377917]}
  - name: C-DS
    type: DS
    centre: [21.817239, 2.428501]
    size: [0.7, 0.35]
    yaw: 0
    input: {normal: [0, 1], point: [21.817239, 3.003501]}
    output: {normal: [0, -1], point: [21.817239, 1.853501]}
  - name: C-SS
    type: SS
    centre: [21.498124, 4.89056]
    size: [0.7, 0.35]
    yaw: 1.57079632679
    input: {normal: [-1, 0], point: [20.923124, 4.89056]}
    output: {normal: [1, 0], point: [22.073124, 4.89056]}
  - name: M-BS
    type: BS
    centre: [2.553882, 8.163535]
    size: [0.7, 0.35]
    yaw: 0
    input: {normal: [0, -1], point: [2.553882, 7.588535]}
    output: {normal: [0, 1], point: [2.553882, 8.738535]}
  - name: M-CS1
    type: CS
    centre: [4.712965, 11.205528]
    size: [0.7, 0.35]
    yaw: 1.57079632679
    input: {normal: [1, 0], point: [5.287965, 11.205528]}
    output: {normal: [-1, 0], point: [4.137965, 11.205528]}
  - name: M-CS2
    type: CS
    centre: [5.216764, 5.153967]
    size: [0.7, 0.35]
    yaw: 0
    input: {normal: [0, -1], point: [5.216764, 4.578967]}
    output: {normal: [0, 1], point: [5.216764, 5.728967]}
  - name: M-RS1
    type: RS
    centre: [11.612414, 2.399513]
    size: [0.7, 0.35]
    yaw: 1.57079632679
    input: {normal: [1, 0], point: [12.187414, 2.399513]}
    output: {normal: [-1, 0], point: [11.037414, 2.399513]}
  - name: M-RS2
    type: RS
    centre: [18.818512, 10.828417]
    size: [0.7, 0.35]
    yaw: 0
    input: {normal: [0, -1], point: [18.818512, 10.253417]}
    output: {normal: [0, 1], point: [18.818512, 11.403417]}
  - name: M-DS
    type: DS
    centre: [1.892483, 13.675607]
    size: [0.7, 0.35]
    yaw: 1.57079632679
    input: {normal: [-1, 0], point: [1.317483, 13.675607]}
    output: {normal: [1, 0], point: [2.467483, 13.675607]}
  - name: M-SS
    type: SS
    centre: [18.840983, 2.997436]
    size: [0.7, 0.35]
    yaw: 1.57079632679
    input: {normal: [-1, 0], point: [18.265983, 2.997436]}
    output: {normal: [1, 0], point: [19.415983, 2.997436]}
  - name: BS-15
    type: BS
    centre: [14.157478, 11.035728]
    size: [0.7, 0.35]
    yaw: 0
    input: {normal: [0, 1], point: [14.157478, 11.610728]}
    output: {normal: [0, -1], point: [14.157478, 10.460728]}
  - name: CS-16
    type: CS
    centre: [2.503242, 5.255926]
    size: [0.7, 0.35]
    yaw: 0
    input: {normal: [0, -1], point: [2.503242, 4.680926]}
    output: {normal: [0, 1], point: [2.503242, 5.830926]}
  - name: CS-17
    type: CS
    centre: [7.98447, 13.755208]
    size: [0.7, 0.35]
    yaw: 1.57079632679
    input: {normal: [-1, 0], point: [7.40947, 13.755208]}
    output: {normal: [1, 0], point: [8.55947, 13.755208]}
  - name: RS-18
    type: RS
    centre: [21.377312, 8.393095]
    size: [0.7, 0.35]
    yaw: 0
    input: {normal: [0, -1], point: [21.377312, 7.818095]}
    output: {normal: [0, 1], point: [21.377312, 8.968095]}
first_aid:
  - [9.040696, 1.543886]
  - [10.240696, 12.521856]
  - [17.164361, 2.771101]
walls:
  - [0, 0, 24, 0.2]
  - [0, 15.8, 24, 16]
  - [0, 0, 0.2, 16]
  - [23.8, 0, 24, 16]
  - [9.540696, 0, 9.740696, 7.183748]
  - [9.540696, 9.183748, 9.740696, 16]
  - [16.464361, 0, 16.664361, 6.151744]
  - [16.464361, 8.151744, 16.664361, 16]
furniture:
  []
