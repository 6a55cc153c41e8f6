// The pages keep their inputs in the address bar with history.replaceState (a clientside
// callback), which Dash's own location component does not see. Following a link to the page
// already shown (its navbar entry) would then leave the page as it is but drop the query from
// the address bar; this puts the page's query back, so the address bar always matches the page.
window.aweUrlSync = window.aweUrlSync || {path: null, query: ""};
window.addEventListener("_dashprivate_pushstate", function () {
    const sync = window.aweUrlSync;
    if (sync.path === window.location.pathname && window.location.search !== sync.query) {
        window.history.replaceState(window.history.state, "",
                                    window.location.pathname + sync.query);
    }
}, true);
