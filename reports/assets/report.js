// icarus fit report: draws the page's plots with dygraphs (inlined above) from the
// data block #icarus-data. Not a plotting library: it only configures Dygraph
// instances, links the time axes of a test, and tells the reader (and a test, through
// data- attributes on each plot and on <body>) what was drawn and what failed.
(function () {
  'use strict';
  var errors = [];
  function report_error(msg) {
    errors.push(msg);
    var box = document.getElementById('script-errors');
    if (box) {
      box.hidden = false;
      box.textContent = 'Some plots could not be drawn:\n' + errors.join('\n');
    }
    document.body.setAttribute('data-script-errors', String(errors.length));
  }
  window.addEventListener('error', function (e) { report_error(e.message || String(e)); });

  // what a graph drew: its data points inside the plot area, and non-blank canvas pixels
  function mark_drawn(g) {
    var pts = 0;
    var layout = g.layout_;
    if (layout && layout.points) {
      layout.points.forEach(function (s) {
        s.forEach(function (p) {
          if (isFinite(p.canvasx) && isFinite(p.canvasy)) pts++;
        });
      });
    }
    var ink = 0;
    g.graphDiv.querySelectorAll('canvas').forEach(function (c) {
      if (!c.width || !c.height) return;
      var d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      for (var i = 3; i < d.length; i += 4) if (d[i] !== 0) ink++;
    });
    var div = g.maindiv_ || g.graphDiv.parentNode;
    div.setAttribute('data-points', String(pts));
    div.setAttribute('data-ink', String(ink));
  }

  // zooming one graph of a group sets the same time range on the others
  function link_group(graphs) {
    var busy = false;
    graphs.forEach(function (g) {
      g.updateOptions({
        drawCallback: function (me, initial) {
          if (initial || busy) return;
          busy = true;
          var range = me.xAxisRange();
          var reset = !me.isZoomed('x');
          graphs.forEach(function (o) {
            if (o !== me) o.updateOptions(reset ? { dateWindow: null } : { dateWindow: range });
          });
          busy = false;
        }
      }, true);
    });
  }

  function event_lines(markers) {
    return function (ctx, area, g) {
      markers.forEach(function (m) {
        var x = g.toDomXCoord(m.t);
        if (!(x >= area.x && x <= area.x + area.w)) return;
        ctx.save();
        ctx.strokeStyle = m.record ? '#22aa77' : '#999999';
        ctx.setLineDash(m.record ? [] : [4, 3]);
        ctx.beginPath();
        ctx.moveTo(x, area.y);
        ctx.lineTo(x, area.y + area.h);
        ctx.stroke();
        ctx.restore();
      });
    };
  }

  function grey_spans(spans) {
    return function (ctx, area, g) {
      ctx.save();
      ctx.fillStyle = 'rgba(200,200,200,0.45)';
      spans.forEach(function (s) {
        var a = Math.max(area.x, g.toDomXCoord(s[0])), b = Math.min(area.x + area.w, g.toDomXCoord(s[1]));
        if (b > a) ctx.fillRect(a, area.y, b - a, area.h);
      });
      ctx.restore();
    };
  }

  function both(f, h) { return function (ctx, area, g) { f(ctx, area, g); h(ctx, area, g); }; }

  function make(div_id, rows, opts) {
    var div = document.getElementById(div_id);
    if (!div) { report_error('no element ' + div_id); return null; }
    try {
      var g = new Dygraph(div, rows, opts);
      g.maindiv_ = div;
      mark_drawn(g);
      return g;
    } catch (e) {
      report_error(div_id + ': ' + (e && e.message ? e.message : String(e)));
      return null;
    }
  }

  var data = JSON.parse(document.getElementById('icarus-data').textContent);
  var drawn = 0;
  data.tests.forEach(function (test, k) {
    var group = [];
    test.channels.forEach(function (ch, c) {
      if (ch.t.length === 0) return;  // no sample in the shown span: the page says so, nothing to draw
      var n = ch.t.length, main = [], res = [];
      for (var i = 0; i < n; i++) {
        var u = ch.used[i] === 1;
        main.push([ch.t[i], u ? ch.y[i] : null, u ? null : ch.y[i], ch.m0[i], ch.m[i]]);
        res.push([ch.t[i], ch.r[i]]);
      }
      var sparse = n < 400;
      var label = ch.name + ' [' + ch.unit + ']';
      var g = make('plot-' + k + '-' + c, main, {
        labels: ['t [s]', 'measured', 'measured, not fitted', 'model at the initial point', 'fitted model'],
        colors: ['#222222', '#aaaaaa', '#3070c0', '#d02020'],
        series: {
          'measured': { strokeWidth: sparse ? 0 : 1, drawPoints: sparse, pointSize: 2 },
          'measured, not fitted': { strokeWidth: sparse ? 0 : 1, drawPoints: sparse, pointSize: 2 },
          'model at the initial point': { strokePattern: [6, 4], strokeWidth: 1.4 },
          'fitted model': { strokeWidth: 1.8 }
        },
        ylabel: label,
        labelsDiv: 'legend-' + k + '-' + c,
        labelsSeparateLines: true,
        legend: 'always',
        underlayCallback: both(grey_spans(ch.excluded), event_lines(test.markers)),
        title: test.id + ': ' + ch.name,
        titleHeight: 22
      });
      var r = make('res-' + k + '-' + c, res, {
        labels: ['t [s]', 'residual [sigma]'],
        colors: ['#d02020'],
        strokeWidth: sparse ? 0 : 1,
        drawPoints: sparse,
        pointSize: 2,
        ylabel: 'residual [sigma]',
        xlabel: 'record time t [s]',
        legend: 'onmouseover',
        underlayCallback: both(grey_spans(ch.excluded), function (ctx, area, gr) {
          ctx.save();
          [0, -2, 2].forEach(function (v) {
            var y = gr.toDomYCoord(v);
            if (!(y >= area.y && y <= area.y + area.h)) return;
            ctx.strokeStyle = v === 0 ? '#666666' : '#bbbbbb';
            ctx.beginPath(); ctx.moveTo(area.x, y); ctx.lineTo(area.x + area.w, y); ctx.stroke();
          });
          ctx.restore();
        })
      });
      var h = ch.hist, hist = [];
      for (var b = 0; b < h.density.length; b++) {
        var x0 = h.lo + b * h.width;
        hist.push([x0, h.density[b], null]);
        hist.push([x0 + 0.5 * h.width, null, h.normal[b]]);
      }
      hist.push([h.lo + h.density.length * h.width, 0, null]);
      var hg = make('hist-' + k + '-' + c, hist, {
        labels: ['residual [sigma]', 'residuals (density)', 'unit normal'],
        colors: ['#d02020', '#222222'],
        connectSeparatedPoints: true,
        series: { 'residuals (density)': { stepPlot: true, fillGraph: true, strokeWidth: 1 },
                  'unit normal': { strokeWidth: 1.5 } },
        xlabel: 'residual [sigma]',
        title: 'n = ' + h.n + (h.below + h.above > 0 ? ' (' + (h.below + h.above) + ' beyond 5 sigma)' : ''),
        titleHeight: 18,
        legend: 'onmouseover'
      });
      [g, r, hg].forEach(function (x) { if (x) drawn++; });
      if (g && r) {
        // hovering a time on one of the pair shows it on the other
        g.updateOptions({
          highlightCallback: function (e, x, pts, row) { r.setSelection(row); },
          unhighlightCallback: function () { r.clearSelection(); }
        }, true);
        r.updateOptions({
          highlightCallback: function (e, x, pts, row) { g.setSelection(row); },
          unhighlightCallback: function () { g.clearSelection(); }
        }, true);
      }
      if (g) group.push(g);
      if (r) group.push(r);
    });
    link_group(group);
  });
  if (data.cost.length > 0) {
    var cost = make('cost-plot', data.cost.map(function (c) { return [c[0], c[1]]; }), {
      labels: ['evaluation #', 'cost'], logscale: true, drawPoints: true, pointSize: 2,
      xlabel: 'iteration (all stages, in order)', ylabel: 'cost', colors: ['#3070c0']
    });
    if (cost) drawn++;
  }
  data.profiles.forEach(function (p, i) {
    var g = make('profile-' + i, p.points, {
      labels: [p.id, 'cost'], drawPoints: true, pointSize: 3, xlabel: p.id, ylabel: 'cost (others refitted)',
      colors: ['#3070c0'], title: 'profile of ' + p.id, titleHeight: 20
    });
    if (g) drawn++;
  });
  document.body.setAttribute('data-plots-drawn', String(drawn));
  if (!document.body.hasAttribute('data-script-errors')) document.body.setAttribute('data-script-errors', '0');
})();
