%YAML:1.0
---
cÿÿÿÿamera_matrix: 1
