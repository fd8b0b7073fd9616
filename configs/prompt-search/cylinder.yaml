# CylinderWake-v1 reward candidates for `prompts --candidates` (studies/prompt_search.py): the paper's binned C_P^2
# template, the default's drag-amount ladder raw and contrasted with the rest state's sentence (xi = 0: "heavy").
- name: paper
  goal: "Drag is negligible, well done, C_P^2 = 0.000"
  template:
    format: "{drag}, C_P^2 = {cp2:.3f}"
    quantities:
      cp2: 'info["C_P"] ** 2'
    labels:
      drag:
        of: cp2
        edges: [0.01, 0.05, 0.10, 0.20, 0.35]
        names: ["Drag is negligible, well done", "Drag is minimal with slight resistance",
                "Drag is mild but noticeable", "Drag is moderate and affecting motion",
                "Drag is strong and significantly slowing flow",
                "Severe drag condition detected, flow heavily impeded"]
- &ladder
  name: ladder
  goal: "The body feels no drag"
  template:
    format: "The body feels {amount} drag"
    quantities:
      drag: 'abs(info["C_P"])'
    labels:
      amount:
        of: drag
        edges: [0.05, 0.15, 0.25, 0.4, 0.6, 0.8, 1.0]
        names: ["no", "almost no", "very little", "little", "some", "a lot of", "much", "heavy"]
- <<: *ladder
  name: ladder-contrast
  reward_transform: {kind: contrast, baseline: "The body feels heavy drag"}
