study: a
---
study: b
