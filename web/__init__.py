"""The web app's server side: the Dash app factory (:mod:`web.app`), its access control
(:mod:`web.auth`) and its static files (``web/assets/``). The pages are the ``pages``
package; their figures, the ``figures`` package.

``python -m web`` serves the app (as ``python app.py`` does in a checkout).
"""
