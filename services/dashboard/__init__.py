"""The live dashboard: workers, their frames, the sentences and the learning curves, in a browser.

`hub` holds what the page shows and fans it out to each browser; `bridge` feeds it from Zenoh; `app` serves the
page and the server-sent event stream.
"""
