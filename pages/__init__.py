"""Pages of the web app, one module each (``dash.register_page``); helpers start with ``_``."""
