"""awe-ltol's one command (:mod:`awe_ltol.cli`, ``awe-ltol``) and public Python API
(:mod:`awe_ltol.api`, docs/api.md): the floor above every other package, below nothing."""
