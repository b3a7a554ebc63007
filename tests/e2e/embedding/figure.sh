# the chart as SVG, drawn by the same code as the page (text stays text)
wheelrail plot --chart pdf --preset marr --samples 1000 --width 1200 --height 520 --out marr-pdf.svg
# a PDF of it, for pdflatex
rsvg-convert --format=pdf --output=marr-pdf.pdf marr-pdf.svg
